#include "geometry/distances.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace echoloc {

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).norm();
}

double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                        const Eigen::Vector2d& d) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return 0.0;  // proper crossing
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

// Bounding box of the annular sector {r in [r0, r1], bearing in [a0, a1]} around c.
Eigen::AlignedBox2d sector_box(const Eigen::Vector2d& c, double r0, double r1, double a0, double a1) {
  Eigen::AlignedBox2d box;
  if (a1 - a0 >= 2.0 * std::numbers::pi) {
    box.extend(c - Eigen::Vector2d::Constant(r1));
    box.extend(c + Eigen::Vector2d::Constant(r1));
    return box;
  }
  const Eigen::Vector2d u0(std::cos(a0), std::sin(a0)), u1(std::cos(a1), std::sin(a1));
  for (double r : {r0, r1}) {
    box.extend(c + r * u0);
    box.extend(c + r * u1);
  }
  // The outer arc's extreme points: bearings that are multiples of 90 degrees inside [a0, a1].
  const double quarter = 0.5 * std::numbers::pi;
  const Eigen::Vector2d axes[4] = {{1.0, 0.0}, {0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0}};
  for (double k = std::ceil(a0 / quarter); k * quarter <= a1; k += 1.0) {
    box.extend(c + r1 * axes[static_cast<int>(std::fmod(std::fmod(k, 4.0) + 4.0, 4.0))]);
  }
  return box;
}

}  // namespace echoloc
