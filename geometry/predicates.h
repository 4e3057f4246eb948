#pragma once
// The exact orientation predicate (CGAL, Exact_predicates_inexact_constructions_kernel) that
// every free-side, wedge and occlusion test of geometry/ is built on. Internal to geometry/.
#include <cmath>

#include <Eigen/Core>

namespace echoloc::detail {

// CGAL's exact orientation, for the cases the floating-point filter below cannot decide.
int exact_orientation(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r);

// +1 if r is left of the directed line p -> q, -1 if right, 0 if collinear: exactly. The
// determinant in doubles decides whenever it exceeds its rounding error bound (Shewchuk's
// orient2d error bound A, (3 + 16 eps) eps (|l| + |r|), eps = 2^-53: the sign is then certain);
// otherwise CGAL's exact predicate does. Inline: it is the innermost test of matching.
inline int orientation(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
  const double left = (q.x() - p.x()) * (r.y() - p.y()), right = (q.y() - p.y()) * (r.x() - p.x());
  const double det = left - right, bound = 3.3306690738754716e-16 * (std::abs(left) + std::abs(right));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return exact_orientation(p, q, r);
}

// Exact: do the closed segments ab and cd share a point?
bool segments_intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                        const Eigen::Vector2d& d);

// Does the closed segment ab come strictly closer than r to the centre c?
bool segment_within(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, double r);

}  // namespace echoloc::detail
