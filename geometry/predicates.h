#pragma once
// The exact orientation predicate (CGAL, Exact_predicates_inexact_constructions_kernel) that
// every free-side, wedge and occlusion test of geometry/ is built on. Internal to geometry/.
#include <Eigen/Core>

namespace echoloc::detail {

// +1 if r is left of the directed line p -> q, -1 if right, 0 if collinear: exactly.
int orientation(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r);

// Exact: do the closed segments ab and cd share a point?
bool segments_intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c, const Eigen::Vector2d& d);

// Does the closed segment ab come strictly closer than r to the centre c?
bool segment_within(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    double r);

}  // namespace echoloc::detail
