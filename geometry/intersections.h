#pragma once
// Line and circle position constraints (thesis Figs. 3-5 to 3-7) and their intersections.
// A return matched to a plane puts the sensor on a line parallel to the plane at the measured
// range; a return matched to a corner, edge or cylinder puts it on a circle around the target.
#include <Eigen/Core>

namespace echoloc {

// The line { x : n . x = c } with |n| = 1.
struct Line {
  Eigen::Vector2d n;
  double c;
};

struct Circle {
  Eigen::Vector2d centre;
  double radius;
};

// Zero, one or two intersection points.
struct Intersections {
  int count = 0;
  Eigen::Vector2d p[2];
  void add(const Eigen::Vector2d& q) { p[count++] = q; }
};

// Lines: one point unless parallel (|sin| below 1e-9 gives none: position is unconstrained).
Intersections intersect(const Line& l1, const Line& l2);
// Line and circle, and two circles. Noisy ranges make near-tangent constraints miss by a little:
// when they miss by no more than `slack` the closest-approach point is returned (one point).
Intersections intersect(const Line& l, const Circle& c, double slack = 0.0);
Intersections intersect(const Circle& c1, const Circle& c2, double slack = 0.0);

}  // namespace echoloc
