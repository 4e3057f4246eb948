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
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}

// Bounding box of the annular sector {r in [r0, r1], bearing in [a0, a1]} around c.
Eigen::AlignedBox2d sector_box(const Eigen::Vector2d& c, double r0, double r1, double a0, double a1) {
  return sector_box(c, r0, r1, {std::cos(a0), std::sin(a0)}, {std::cos(a1), std::sin(a1)}, a1 - a0);
}

Eigen::AlignedBox2d sector_box(const Eigen::Vector2d& c, double r0, double r1, const Eigen::Vector2d& u0,
                               const Eigen::Vector2d& u1, double span) {
  Eigen::AlignedBox2d box;
  if (span >= 2.0 * std::numbers::pi) {
    box.extend(c - Eigen::Vector2d::Constant(r1));
    box.extend(c + Eigen::Vector2d::Constant(r1));
    return box;
  }
  for (double r : {r0, r1}) {
    box.extend(c + r * u0);
    box.extend(c + r * u1);
  }
  // The outer arc's extreme points: the axis directions swept from u0 to u1 counter-clockwise.
  // Up to half a turn, those left of u0, right of u1 and on the side of u0 + u1 (the sweep's
  // bisector); beyond, all but those strictly inside the sweep back from u1 to u0 (whose
  // bisector u0 + u1 is then). Rounding errs towards a larger box.
  const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  constexpr double kSlack = 1e-12;
  const Eigen::Vector2d mid = u0 + u1;
  const Eigen::Vector2d axes[4] = {{1.0, 0.0}, {0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0}};
  for (const Eigen::Vector2d& d : axes) {
    const bool swept = span <= std::numbers::pi
                           ? cross(u0, d) >= -kSlack && cross(d, u1) >= -kSlack && d.dot(mid) >= -kSlack
                           : !(cross(u1, d) > kSlack && cross(d, u0) > kSlack && d.dot(mid) > kSlack);
    if (swept) box.extend(c + r1 * d);
  }
  return box;
}

}  // namespace echoloc
