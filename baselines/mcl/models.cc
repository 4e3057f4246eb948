#include "baselines/mcl/models.h"

#include <cmath>
#include <numbers>
#include <numeric>

#include "geometry/errors.h"

namespace echoloc {
namespace {

constexpr double kPureTurn = 1e-3;  // metres: a shorter translation is a turn in place

// sample(b^2) of Table 5.4: zero mean, variance b^2.
double sample(double variance, std::mt19937_64& rng) {
  if (!(variance > 0.0)) return 0.0;
  return std::normal_distribution<double>(0.0, std::sqrt(variance))(rng);
}

}  // namespace

OdometryIncrement odometry_increment(const Pose2& prev, const Pose2& now) {
  OdometryIncrement u;
  const double dx = now.x - prev.x, dy = now.y - prev.y;
  u.trans = std::hypot(dx, dy);
  if (u.trans >= kPureTurn) u.rot1 = wrap_angle(std::atan2(dy, dx) - prev.theta);
  if (std::abs(u.rot1) > 0.5 * std::numbers::pi) {  // backwards
    u.rot1 = wrap_angle(u.rot1 - std::numbers::pi);
    u.trans = -u.trans;
  }
  u.rot2 = wrap_angle(now.theta - prev.theta - u.rot1);
  return u;
}

Pose2 sample_motion_model_odometry(const Pose2& pose, const OdometryIncrement& u, const MotionNoise& n,
                                   std::mt19937_64& rng) {
  const double r1 = u.rot1 * u.rot1, r2 = u.rot2 * u.rot2, t2 = u.trans * u.trans;
  const double rot1 = u.rot1 - sample(n.rot_rot * r1 + n.rot_trans * t2, rng);
  const double trans = u.trans - sample(n.trans_trans * t2 + n.trans_rot * (r1 + r2), rng);
  const double rot2 = u.rot2 - sample(n.rot_rot * r2 + n.rot_trans * t2, rng);
  return {pose.x + trans * std::cos(pose.theta + rot1), pose.y + trans * std::sin(pose.theta + rot1),
          wrap_angle(pose.theta + rot1 + rot2)};
}

double beam_likelihood(std::optional<double> z, std::optional<double> expected, const MclBeamModel& m) {
  const double span = m.max_range - m.min_range;
  if (expected && *expected >= m.max_range) expected.reset();
  const double sigma = expected ? m.sigma_hit + m.sigma_hit_per_metre * *expected : 0.0;
  if (!z || *z >= m.max_range) {  // no echo: the max component, and a hit that fell beyond range
    const double hit_beyond =
        expected ? 0.5 * std::erfc((m.max_range - *expected) / (sigma * std::numbers::sqrt2)) : 1.0;
    return m.z_max + m.z_hit * hit_beyond;
  }
  double p = m.z_rand / span;
  // Short readings lie between min_range and z*, exponentially fewer with range.
  const double far = (expected ? *expected : m.max_range) - m.min_range, near = *z - m.min_range;
  if (near <= far && far > 0.0)
    p += m.z_short * m.lambda_short * std::exp(-m.lambda_short * near) / (1.0 - std::exp(-m.lambda_short * far));
  if (expected) {
    const double d = (*z - *expected) / sigma;
    if (std::abs(d) < 10.0)
      p += m.z_hit * std::exp(-0.5 * d * d) / (sigma * std::sqrt(2.0 * std::numbers::pi));  // else < 1e-22
  }
  return p;
}

std::vector<int> low_variance_sample(std::span<const double> weights, int count, std::mt19937_64& rng) {
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  if (!(total > 0.0) || weights.empty() || count < 0) throw ConfigError("low_variance_sample: no positive weight");
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(count));
  const double step = total / count;
  double r = std::uniform_real_distribution<double>(0.0, step)(rng), c = weights[0];
  std::size_t i = 0;
  for (int m = 0; m < count; ++m) {
    const double u = r + m * step;
    while (u > c && i + 1 < weights.size()) c += weights[++i];
    out.push_back(static_cast<int>(i));
  }
  return out;
}

double kld_sample_bound(int bins, double epsilon, double z) {
  if (bins < 2) return 1.0;
  const double k = bins - 1, a = 2.0 / (9.0 * k);
  const double b = 1.0 - a + std::sqrt(a) * z;
  return k / (2.0 * epsilon) * b * b * b;
}

}  // namespace echoloc
