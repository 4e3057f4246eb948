#pragma once
// The probabilistic models of Monte Carlo localization (baselines/mcl/mcl.h), after Thrun, Burgard
// and Fox, *Probabilistic Robotics* (2005):
//
//  - sample_motion_model_odometry (Table 5.6): the odometry increment between two frames as
//    rot1 - trans - rot2, each perturbed by zero-mean Gaussian noise of variance
//      var(rot1)  = a1 rot1^2 + a2 trans^2,   var(trans) = a3 trans^2 + a4 (rot1^2 + rot2^2),
//      var(rot2)  = a1 rot2^2 + a2 trans^2;
//  - the beam model of a range finder (section 6.3, Eq. 6.12), a mixture of a Gaussian around
//    the expected range z* (hit), an exponential of unexpected near obstacles (short), a point
//    mass at "no echo" (max) and a uniform density (rand);
//  - the low-variance sampler (Table 4.4): one random number, N evenly spaced pointers;
//  - the KLD sample-size bound (Table 8.4, after Fox 2003): how many samples keep the K-L
//    divergence between the sample-based and the true posterior under epsilon with probability
//    1 - delta, given the k histogram bins the samples occupy.
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "geometry/pose2.h"

namespace echoloc {

// Table 5.6's alphas (variance form: rad^2 per rad^2, rad^2 per m^2, m^2 per m^2, m^2 per rad^2).
// The defaults are several times the drift of data/odometry.h's default odometry (a particle
// filter needs the spread), tuned on the shipped building1 drive.
struct MotionNoise {
  double rot_rot = 0.05;      // a1: rotation variance from rotation (4.3 deg std per 15 deg turn)
  double rot_trans = 0.01;    // a2: rotation variance from translation (0.9 deg std per 0.15 m)
  double trans_trans = 0.01;  // a3: translation variance from translation (1.5 cm std per 0.15 m)
  double trans_rot = 0.005;   // a4: translation variance from rotation
};

// The odometry increment from odom_prev to odom_now as (rot1, trans, rot2). A pure turn (trans
// under 1 mm) has rot1 = 0; a step backwards (|rot1| > 90 deg) is a negative trans with rot1
// turned by 180 degrees, so reversing does not read as two half turns.
struct OdometryIncrement {
  double rot1 = 0.0, trans = 0.0, rot2 = 0.0;
};
OdometryIncrement odometry_increment(const Pose2& odom_prev, const Pose2& odom_now);

// Table 5.6: a sample of the pose after the increment, starting from `pose`.
Pose2 sample_motion_model_odometry(const Pose2& pose, const OdometryIncrement& u, const MotionNoise& noise,
                                   std::mt19937_64& rng);

// Eq. 6.12, with the mixture weights summing to 1 and ranges in [min_range, max_range]; a
// return at or beyond max_range, or none, is "no echo".
struct MclBeamModel {
  double z_hit = 0.75, z_short = 0.05, z_max = 0.05, z_rand = 0.15;
  double sigma_hit = 0.05;            // metres: hit sigma at zero range ...
  double sigma_hit_per_metre = 0.01;  // ... growing with the expected range (Polaroid: ~1 %)
  double lambda_short = 0.5;          // 1/m: the short component's decay
  double min_range = 0.0, max_range = 10.0;
};

// p(z | z*): a density (per metre) for a range z, a probability for no echo (z empty). The
// short component is an exponential truncated to [min_range, z*] (Eq. 6.7 from min_range). An
// expected z* that is empty (nothing within the cone and range) puts the hit mass on "no echo";
// a Gaussian hit beyond max_range is heard as no echo as well, so the density over
// [min_range, max_range] plus the no-echo probability is 1 (up to the Gaussian's tail below
// min_range).
double beam_likelihood(std::optional<double> z, std::optional<double> expected, const MclBeamModel& model);

// Table 4.4: `count` indices drawn from the weights (any non-negative scale, not all zero) with
// one uniform number: index i comes floor or ceil of count * w_i / sum(w) times.
std::vector<int> low_variance_sample(std::span<const double> weights, int count, std::mt19937_64& rng);

// Table 8.4's bound for k >= 2 occupied bins: (k - 1) / (2 epsilon) * (1 - 2 / (9 (k - 1)) +
// sqrt(2 / (9 (k - 1))) z)^3, with z the upper 1 - delta quantile of the standard normal.
double kld_sample_bound(int bins, double epsilon, double z_quantile);

}  // namespace echoloc
