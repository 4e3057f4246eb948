#include "data/odometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "data/simulator.h"
#include "geometry/errors.h"

namespace echoloc {
namespace {

void check(double v, const char* name) {
  if (!std::isfinite(v)) throw ConfigError(std::string("odometry: ") + name + " is not finite");
}

void check_sigma(double v, const char* name) {
  check(v, name);
  if (v < 0.0) throw ConfigError(std::string("odometry: ") + name + " must be >= 0");
}

}  // namespace

OdometryConfig OdometryConfig::perfect() {
  OdometryConfig c;
  c.translation_sigma = c.heading_sigma_per_metre = c.rotation_sigma = 0.0;
  c.translation_scale = c.rotation_scale = c.curvature_bias = 0.0;
  return c;
}

Pose2 measure_increment(const Pose2& delta, const OdometryConfig& c, std::mt19937_64& rng) {
  check_sigma(c.translation_sigma, "translation_sigma");
  check_sigma(c.heading_sigma_per_metre, "heading_sigma_per_metre");
  check_sigma(c.rotation_sigma, "rotation_sigma");
  check(c.translation_scale, "translation_scale");
  check(c.rotation_scale, "rotation_scale");
  check(c.curvature_bias, "curvature_bias");
  const Variates v{rng()};

  // rotate - translate - rotate; driving backwards is a negative distance.
  double rot1 = 0.0, trans = std::hypot(delta.x, delta.y);
  if (trans > 1e-12) {
    rot1 = std::atan2(delta.y, delta.x);
    if (std::abs(rot1) > 0.5 * std::numbers::pi) {
      rot1 = wrap_angle(rot1 - std::numbers::pi);
      trans = -trans;
    }
  } else {
    trans = 0.0;
  }
  const double rot2 = wrap_angle(delta.theta - rot1);
  const double dist = std::abs(trans);

  const double half_heading_var = 0.5 * c.heading_sigma_per_metre * c.heading_sigma_per_metre * dist;
  const double rv = c.rotation_sigma * c.rotation_sigma;
  const double bias = 0.5 * c.curvature_bias * trans;  // half before, half after the translation
  const double t_m = trans * (1.0 + c.translation_scale) + c.translation_sigma * std::sqrt(dist) * v.normal(0);
  const double r1_m =
      rot1 * (1.0 + c.rotation_scale) + bias + std::sqrt(rv * std::abs(rot1) + half_heading_var) * v.normal(2);
  const double r2_m =
      rot2 * (1.0 + c.rotation_scale) + bias + std::sqrt(rv * std::abs(rot2) + half_heading_var) * v.normal(4);
  return {t_m * std::cos(r1_m), t_m * std::sin(r1_m), wrap_angle(r1_m + r2_m)};
}

CarriedSigma carried_sigma(const OdometryConfig& c, double travelled) {
  const double L = std::max(0.0, travelled);
  const double st = c.translation_sigma, sh = c.heading_sigma_per_metre;
  const double along = st * st * L + std::pow(c.translation_scale * L, 2);
  const double lateral = sh * sh * L * L * L / 3.0 + std::pow(0.5 * c.curvature_bias * L * L, 2);
  const double heading = sh * sh * L + std::pow(c.curvature_bias * L, 2);
  return {std::sqrt(along + lateral), std::sqrt(heading)};
}

std::vector<Pose2> integrate_odometry(std::span<const Pose2> truth, const OdometryConfig& config,
                                      std::mt19937_64& rng) {
  std::vector<Pose2> odom;
  if (truth.empty()) return odom;
  odom.reserve(truth.size());
  odom.push_back(config.start_at_truth ? truth[0] : Pose2{});
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const Pose2 delta = truth[k - 1].inverse().compose(truth[k]);
    odom.push_back(odom.back().compose(measure_increment(delta, config, rng)));
  }
  return odom;
}

}  // namespace echoloc
