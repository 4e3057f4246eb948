#include "support/laser.h"

#include <cmath>
#include <numbers>

namespace echoloc::testing {

double cast_ray(const std::vector<Target>& world, const Eigen::Vector2d& o, double angle) {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  double best = -1.0;
  auto offer = [&](double t) {
    if (t > 1e-9 && (best < 0.0 || t < best)) best = t;
  };
  for (const Target& t : world) {
    if (t.type == TargetType::Plane) {
      const Eigen::Vector2d e = t.b - t.a;
      const double denom = cross(d, e);
      if (std::abs(denom) < 1e-12) continue;
      const double s = cross(t.a - o, e) / denom, u = cross(t.a - o, d) / denom;
      if (u >= 0.0 && u <= 1.0) offer(s);
    } else if (t.type == TargetType::Cylinder) {
      const Eigen::Vector2d m = o - t.a;
      const double b = m.dot(d), c = m.squaredNorm() - t.radius * t.radius, disc = b * b - c;
      if (disc >= 0.0) offer(-b - std::sqrt(disc));
    }
  }
  return best;
}

LaserScan laser_scan(const std::vector<Target>& world, const Pose2& pose, const LaserConfig& config,
                     std::mt19937_64* rng) {
  LaserScan scan;
  scan.pose = scan.odom = pose;
  scan.start_angle = -std::numbers::pi / 2.0;
  scan.angular_resolution = std::numbers::pi / (config.beams - 1);
  scan.max_range = config.max_range;
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = 0; i < config.beams; ++i) {
    double r = cast_ray(world, pose.translation(), pose.theta + scan.start_angle + i * scan.angular_resolution);
    if (r >= 0.0 && rng && config.sigma > 0.0) r += config.sigma * noise(*rng);
    scan.ranges.push_back(r >= 0.0 && r < config.max_range ? r : config.max_range);
  }
  return scan;
}

}  // namespace echoloc::testing
