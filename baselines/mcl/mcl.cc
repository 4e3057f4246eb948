#include "baselines/mcl/mcl.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <thread>
#include <unordered_set>

#include "baselines/mcl/cluster.h"
#include "geometry/errors.h"

namespace echoloc {
namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

// log prod_i p(z_i | z*_i(x)) for the robot at x (Eq. 6.12 over the ring); -inf off free space.
double log_likelihood(const MclMap& map, const MclBeamModel& beam, std::span<const Pose2> sensors,
                      std::span<const std::optional<double>> z, const Pose2& x) {
  if (!map.free(x.translation())) return kNever;
  const double c = std::cos(x.theta), s = std::sin(x.theta);
  double product = 1.0, sum = 0.0;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const Pose2& m = sensors[i];  // x.compose(m), the sensor in the map frame
    const Eigen::Vector2d at(x.x + c * m.x - s * m.y, x.y + s * m.x + c * m.y);
    product *= beam_likelihood(z[i], map.expected_range(at, x.theta + m.theta), beam);
    if (product < 1e-150) {  // fold into the log before it underflows
      sum += std::log(product);
      product = 1.0;
    }
  }
  return sum + std::log(product);
}

// Adds each particle's log-likelihood for frame `z` to its log-weight, on `threads` threads
// (disjoint slices: the result does not depend on the thread count).
void weigh(const MclMap& map, const MclBeamModel& beam, std::span<const Pose2> sensors,
           std::span<const std::optional<double>> z, std::span<const Pose2> particles, double exponent,
           std::vector<double>& log_w, int threads) {
  auto slice = [&](std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) log_w[k] += exponent * log_likelihood(map, beam, sensors, z, particles[k]);
  };
  const std::size_t n = particles.size(), per = (n + threads - 1) / std::max(threads, 1);
  if (threads <= 1 || n < 2048) return slice(0, n);
  std::vector<std::thread> pool;
  for (std::size_t lo = per; lo < n; lo += per) pool.emplace_back(slice, lo, std::min(n, lo + per));
  slice(0, std::min(n, per));
  for (std::thread& t : pool) t.join();
}

// Normalised weights from log-weights; all zero if every particle is impossible.
std::vector<double> normalised(const std::vector<double>& log_w) {
  const double top = *std::max_element(log_w.begin(), log_w.end());
  std::vector<double> w(log_w.size(), 0.0);
  if (top == kNever) return w;
  double total = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k) total += w[k] = std::exp(log_w[k] - top);
  for (double& v : w) v /= total;
  return w;
}

// KLD-sampling (Table 8.4): draws from `weights` and moves by `u` until the samples' bins
// bound the K-L error (and at least kld_min_particles samples), at most `particles`. The
// samples come back ordered by the particle they were drawn from (a counting sort: the same
// set), so they keep the set's memory order for the table look-ups.
std::vector<Pose2> kld_sample(const std::vector<Pose2>& particles, const std::vector<double>& weights,
                              const OdometryIncrement& u, const MclConfig& c, std::mt19937_64& rng) {
  std::vector<double> cumulative(weights.size());
  std::partial_sum(weights.begin(), weights.end(), cumulative.begin());
  std::uniform_real_distribution<double> unit(0.0, cumulative.back());
  auto cell = [](double v, double size) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / size)) & 0x1FFFFF);
  };
  std::unordered_set<std::uint64_t> bins;
  std::vector<std::pair<std::size_t, Pose2>> drawn;  // (parent, sample)
  double needed = c.kld_min_particles;
  while ((drawn.size() < needed || drawn.size() < std::size_t(c.kld_min_particles)) &&
         drawn.size() < std::size_t(c.particles)) {
    const std::size_t parent = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), unit(rng)) - cumulative.begin(), particles.size() - 1);
    const Pose2 x = sample_motion_model_odometry(particles[parent], u, c.motion, rng);
    drawn.emplace_back(parent, x);
    const std::uint64_t key = cell(x.x, c.kld_bin_xy) << 42 | cell(x.y, c.kld_bin_xy) << 21 |
                              cell(x.theta + std::numbers::pi, c.kld_bin_theta);
    if (bins.insert(key).second && bins.size() > 1)
      needed = kld_sample_bound(static_cast<int>(bins.size()), c.kld_epsilon, c.kld_z);
  }
  std::vector<std::size_t> start(particles.size() + 1, 0);
  for (const auto& d : drawn) ++start[d.first + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<Pose2> out(drawn.size());
  for (const auto& d : drawn) out[start[d.first]++] = d.second;
  return out;
}

}  // namespace

MclBeamModel MclConfig::beam_model() const {
  return {.z_hit = z_hit,
          .z_short = z_short,
          .z_max = z_max,
          .z_rand = z_rand,
          .sigma_hit = sigma_hit,
          .sigma_hit_per_metre = sigma_hit_per_metre,
          .lambda_short = lambda_short,
          .min_range = min_range,
          .max_range = max_range};
}

MclMapConfig MclConfig::map_config() const {
  MclMapConfig m;
  m.sensor = sensor;
  m.min_range = min_range;
  m.max_range = max_range;
  m.cell = table_cell;
  m.heading_bins = table_heading_bins;
  m.robot_radius = robot_radius;
  return m;
}

void MclConfig::validate() const {
  auto fail = [](const std::string& what) { throw ConfigError("mcl: " + what); };
  if (particles < 1 || particles > 100000000) fail("particles must be in [1, 1e8]");
  for (double a : {motion.rot_rot, motion.rot_trans, motion.trans_trans, motion.trans_rot})
    if (!(a >= 0.0) || !std::isfinite(a)) fail("motion alphas must be >= 0");
  for (double z : {z_hit, z_short, z_max, z_rand})
    if (!(z >= 0.0)) fail("mixture weights z_hit, z_short, z_max, z_rand must be >= 0");
  if (std::abs(z_hit + z_short + z_max + z_rand - 1.0) > 1e-6)
    fail("mixture weights z_hit + z_short + z_max + z_rand must sum to 1");
  if (!(z_rand > 0.0 || z_short > 0.0) || !(z_max > 0.0))
    fail("z_rand (or z_short) and z_max must be positive: a beam must never rule a particle out");
  if (!(sigma_hit > 0.0) || !(sigma_hit_per_metre >= 0.0)) fail("sigma_hit must be positive, sigma_hit_per_metre >= 0");
  if (!(lambda_short > 0.0)) fail("lambda_short must be positive");
  if (!(likelihood_exponent > 0.0 && likelihood_exponent <= 1.0)) fail("likelihood exponent must be in (0, 1]");
  if (!(resample_threshold >= 0.0 && resample_threshold <= 1.0)) fail("resample threshold must be in [0, 1]");
  if (!(kld_epsilon > 0.0) || !(kld_z > 0.0) || kld_min_particles < 1 || !(kld_bin_xy > 0.0) || !(kld_bin_theta > 0.0))
    fail("KLD epsilon, z, bins and minimum particles must be positive");
  if (!(cluster_xy > 0.0) || !(cluster_theta > 0.0) || max_solutions < 1 || !(min_cluster_weight >= 0.0))
    fail("cluster sizes must be positive, max_solutions at least 1, min_cluster_weight >= 0");
  if (!(match_tolerance > 0.0)) fail("match tolerance must be positive");
  if (threads < 1 || threads > 256) fail("threads must be in [1, 256]");
}

MonteCarloLocalizer::MonteCarloLocalizer(const FeatureMap& map, const MclConfig& config)
    : config_((config.validate(), config)), map_(map, config.map_config()) {}

MclResult MonteCarloLocalizer::localize(const SonarLog& log, int first, int last,
                                        const MclFrameObserver& observer) const {
  const int frames = static_cast<int>(log.frames.size());
  if (first < 0 || first > last || last >= frames)
    throw InputError("frames " + std::to_string(first) + ":" + std::to_string(last) + " out of range: log has " +
                     std::to_string(frames) + " frames");
  for (std::size_t i = 0; i < log.sensors.size(); ++i)
    if (log.sensors[i].translation().norm() > map_.config().sensor_reach)
      throw InputError("sensor " + std::to_string(i) + " is " + std::to_string(log.sensors[i].translation().norm()) +
                       " m from the robot centre, beyond the expected-range table's reach of " +
                       std::to_string(map_.config().sensor_reach) + " m");
  const MclConfig& c = config_;
  const MclBeamModel beam = c.beam_model();
  std::seed_seq seeds{static_cast<std::uint32_t>(c.seed), static_cast<std::uint32_t>(c.seed >> 32),
                      static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(last)};
  std::mt19937_64 rng(seeds);  // one stream per seed and segment
  MclResult out;

  std::vector<Pose2> x(c.particles);
  for (Pose2& p : x) p = map_.sample_free_pose(rng);  // no prior: uniform over free space
  // In table order, so that neighbours in the set look up neighbouring rows (resampling keeps
  // the order): the same draws, far fewer cache misses.
  std::sort(x.begin(), x.end(), [&](const Pose2& a, const Pose2& b) {
    const long long ka = map_.locality_key(a.translation()), kb = map_.locality_key(b.translation());
    return ka < kb || (ka == kb && (a.x < b.x || (a.x == b.x && a.theta < b.theta)));
  });
  std::vector<double> log_w(x.size(), 0.0), w;
  for (int k = first; k <= last; ++k) {
    const Frame& frame = log.frames[k];
    if (frame.ranges.size() != log.sensors.size())
      throw InputError("frame " + std::to_string(k) + ": ranges has " + std::to_string(frame.ranges.size()) +
                       " entries, expected " + std::to_string(log.sensors.size()) + " (one per sensor)");
    if (k > first) {
      const OdometryIncrement u = odometry_increment(log.frames[k - 1].odom, frame.odom);
      if (c.kld) {
        x = kld_sample(x, w, u, c, rng);
        log_w.assign(x.size(), 0.0);
        ++out.resamplings;
      } else {
        for (Pose2& p : x) p = sample_motion_model_odometry(p, u, c.motion, rng);
      }
    }
    weigh(map_, beam, log.sensors, frame.ranges, x, c.likelihood_exponent, log_w, c.threads);
    out.particle_updates += static_cast<long long>(x.size());
    w = normalised(log_w);
    if (w.empty() || std::all_of(w.begin(), w.end(), [](double v) { return v == 0.0; })) {
      // Every particle left the free space: start again from the uniform prior (this frame's
      // weights only).
      for (Pose2& p : x) p = map_.sample_free_pose(rng);
      log_w.assign(x.size(), 0.0);
      weigh(map_, beam, log.sensors, frame.ranges, x, c.likelihood_exponent, log_w, c.threads);
      w = normalised(log_w);
      if (std::all_of(w.begin(), w.end(), [](double v) { return v == 0.0; })) w.assign(x.size(), 1.0 / x.size());
    }
    if (observer) observer(k, x, w);
    double sum_sq = 0.0;
    for (double v : w) sum_sq += v * v;
    if (!c.kld && k < last && 1.0 / sum_sq < c.resample_threshold * x.size()) {
      std::vector<Pose2> next;
      next.reserve(x.size());
      for (int i : low_variance_sample(w, static_cast<int>(x.size()), rng)) next.push_back(x[i]);
      x = std::move(next);
      log_w.assign(x.size(), 0.0);
      w.assign(x.size(), 1.0 / x.size());
      ++out.resamplings;
    }
  }
  out.result.solutions = particle_clusters(map_, x, w, log.sensors, log.frames[last].ranges, c, rng);
  return out;
}

}  // namespace echoloc
