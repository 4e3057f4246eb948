#include "geometry/pose2.h"

#include <cmath>
#include <numbers>

namespace echoloc {

double wrap_angle(double a) {
  constexpr double pi = std::numbers::pi;
  if (a > -pi && a <= pi) return a;  // the common case, without a division
  if (a > pi && a <= 3.0 * pi) return a - 2.0 * pi;
  if (a > -3.0 * pi && a <= -pi) return a + 2.0 * pi;
  a = std::remainder(a, 2.0 * pi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

Eigen::Vector2d Pose2::transform(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
}

Eigen::Vector2d Pose2::inverse_transform(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  const double dx = p.x() - x, dy = p.y() - y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

Pose2 Pose2::compose(const Pose2& o) const {
  const Eigen::Vector2d t = transform(o.translation());
  return {t.x(), t.y(), wrap_angle(theta + o.theta)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-(c * x + s * y), s * x - c * y, wrap_angle(-theta)};
}

bool Pose2::finite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta); }

double circular_mean(std::span<const double> angles) {
  double sx = 0.0, sy = 0.0;
  for (double a : angles) {
    sx += std::cos(a);
    sy += std::sin(a);
  }
  return std::atan2(sy, sx);
}

}  // namespace echoloc
