#pragma once
// Monte Carlo localization (Dellaert, Fox, Burgard and Thrun, ICRA 1999; Thrun et al.,
// *Probabilistic Robotics*, Table 8.2) for global localization from sonar: the baseline that
// search-based relocation (relocation/relocate.h) is measured against.
//
//   particles = M poses uniform over the map's free space, weights equal   // no prior
//   for each frame k = first .. last:
//     if k > first: x = sample_motion_model_odometry(x, odom[k-1] -> odom[k])   // Table 5.6
//     w *= (prod_i p(z_i | z*_i(x)))^e      // beam model (Eq. 6.12) per sonar, z* from MclMap
//     if N_eff = 1 / sum w^2 < threshold * M: low_variance_sampler           // Table 4.4
//   solutions = the particle clusters at frame `last`, heaviest first
//
// e = likelihood_exponent tempers the product of the ring's 24 correlated beams (1: the
// independence of Eq. 6.2; measured, 0.25 keeps the filter from collapsing on a wrong place).
// The expected range z* is the relocator's measurement model (the nearest visible target within
// the cone, Eq. 3.2 and Sec. 3.1), precomputed per map (baselines/mcl/map.h). With `kld` the
// sample set is resampled every frame with an adaptive size (KLD-sampling, Table 8.4): samples
// are drawn until they fill enough histogram bins to bound the K-L error, between
// kld_min_particles and `particles`.
//
// Clusters: the final weighted set is resampled (low variance) and its particles binned in
// (cluster_xy, cluster_xy, cluster_theta) cells; connected occupied cells form a cluster (as
// AMCL's pf_cluster_stats), reported at its mean pose with its share of the particles.
// Deterministic for a given seed and segment, whatever the number of threads.
#include <cstdint>
#include <functional>
#include <numbers>
#include <span>

#include "baselines/mcl/map.h"
#include "baselines/mcl/models.h"
#include "data/sonar_log.h"
#include "maps/feature_map.h"
#include "relocation/solution.h"

namespace echoloc {

struct MclConfig {
  static constexpr double kDeg = std::numbers::pi / 180.0;

  int particles = 10000;  // M (with kld: the most)
  MotionNoise motion;     // Table 5.6's alphas
  // Beam model (Eq. 6.12); min/max range also bound the table's expected ranges.
  double z_hit = 0.75, z_short = 0.05, z_max = 0.05, z_rand = 0.15;  // must sum to 1
  double sigma_hit = 0.05, sigma_hit_per_metre = 0.01, lambda_short = 0.5;
  double min_range = 0.0, max_range = 10.0;  // metres; the CLI takes them from the log
  // The frame's log-likelihood is scaled by this (1: beams independent, Eq. 6.2; smaller
  // tempers the product of correlated beams, as AMCL's subsampling of beams does).
  double likelihood_exponent = 0.25;
  // The visibility cones of the expected range (baselines/mcl/map.h), per target type: the
  // search's sensor model (geometry/sensor_model.h). The defaults are the shipped datasets'
  // sonar (data/simulator.h, realistic): on the
  // building1 drive (20-frame windows, 10000 particles) they localize 10 of 15 segments where
  // the search's single 50-degree cone gives 3 (the search uses its cone as a tolerance, a
  // particle filter as a prediction of which sonars hear an echo).
  SensorModel sensor;
  // The expected-range table (baselines/mcl/map.h).
  double table_cell = 0.1;          // metres
  int table_heading_bins = 72;      // 5 deg
  double robot_radius = 0.3;        // metres: particles keep this clear of walls
  double resample_threshold = 0.5;  // resample when N_eff < threshold * M (1: every frame)
  // KLD-sampling (Table 8.4); off by default.
  bool kld = false;
  double kld_epsilon = 0.05, kld_z = 2.326;  // bound 0.05 with probability 0.99
  int kld_min_particles = 500;
  double kld_bin_xy = 0.5, kld_bin_theta = 10.0 * kDeg;
  // Reported solutions.
  double cluster_xy = 0.5, cluster_theta = 10.0 * kDeg;
  int max_solutions = 5;
  double min_cluster_weight = 0.01;  // share of the particles
  double match_tolerance = 0.10;     // metres: a return within this of z* counts as a match
  std::uint64_t seed = 1;            // with the segment's first and last frames: one stream each
  int threads = 1;                   // weighting threads

  MclBeamModel beam_model() const;
  MclMapConfig map_config() const;
  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

struct MclResult {
  RelocationResult result;         // solutions: the clusters at frame `last`, heaviest first
  long long particle_updates = 0;  // particles moved and weighted over all frames
  int resamplings = 0;
};

// Called after each frame's weighting with the particle set and its normalised weights (before
// any resampling): what the filter believes at that frame.
using MclFrameObserver =
    std::function<void(int frame, std::span<const Pose2> particles, std::span<const double> weights)>;

// Holds the map's precomputed table; localize() is const and thread-safe.
class MonteCarloLocalizer {
 public:
  // Throws ConfigError for an invalid config, InputError for a map without free space.
  MonteCarloLocalizer(const FeatureMap& map, const MclConfig& config);

  // Runs the filter over frames first..last of the log with its sensor ring. Throws InputError
  // for a bad frame range, a frame whose ranges do not match the sensors, or a sensor farther
  // from the robot centre than the table's sensor_reach (0.5 m). The observer, if any, sees every
  // frame; it does not change the result.
  MclResult localize(const SonarLog& log, int first, int last, const MclFrameObserver& observer = {}) const;

  const MclMap& map() const { return map_; }
  const MclConfig& config() const { return config_; }

 private:
  MclConfig config_;
  MclMap map_;
};

}  // namespace echoloc
