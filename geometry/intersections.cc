#include "geometry/intersections.h"

#include <algorithm>
#include <cmath>

namespace echoloc {

Intersections intersect(const Line& l1, const Line& l2) {
  Intersections out;
  const double det = l1.n.x() * l2.n.y() - l1.n.y() * l2.n.x();
  if (std::abs(det) < 1e-9) return out;
  // Cramer's rule on [n1; n2] x = [c1; c2].
  out.add({(l1.c * l2.n.y() - l2.c * l1.n.y()) / det, (l1.n.x() * l2.c - l2.n.x() * l1.c) / det});
  return out;
}

Intersections intersect(const Line& l, const Circle& c, double slack) {
  Intersections out;
  const double d = l.n.dot(c.centre) - l.c;         // signed distance centre -> line
  const Eigen::Vector2d foot = c.centre - d * l.n;  // closest point of the line
  const double h2 = c.radius * c.radius - d * d;
  if (h2 < 0.0) {
    if (std::abs(d) - c.radius <= slack) out.add(foot);
    return out;
  }
  const Eigen::Vector2d t(-l.n.y(), l.n.x());
  const double h = std::sqrt(h2);
  out.add(foot + h * t);
  if (h > 0.0) out.add(foot - h * t);
  return out;
}

Intersections intersect(const Circle& c1, const Circle& c2, double slack) {
  Intersections out;
  const Eigen::Vector2d d = c2.centre - c1.centre;
  const double dist = d.norm();
  if (dist < 1e-12) return out;  // concentric: none or infinitely many
  const Eigen::Vector2d u = d / dist;
  const double outside = dist - c1.radius - c2.radius;           // > 0: circles apart
  const double inside = std::abs(c1.radius - c2.radius) - dist;  // > 0: one inside the other
  if (outside > 0.0 || inside > 0.0) {
    if (std::max(outside, inside) > slack) return out;
    // Midpoint of the two closest points, measured along u from c1.
    double along;
    if (outside > 0.0)
      along = 0.5 * (dist + c1.radius - c2.radius);
    else if (c1.radius > c2.radius)
      along = 0.5 * (dist + c1.radius + c2.radius);
    else
      along = 0.5 * (dist - c1.radius - c2.radius);
    out.add(c1.centre + along * u);
    return out;
  }
  const double a = (c1.radius * c1.radius - c2.radius * c2.radius + dist * dist) / (2.0 * dist);
  const double h = std::sqrt(std::max(0.0, c1.radius * c1.radius - a * a));
  const Eigen::Vector2d mid = c1.centre + a * u, t(-u.y(), u.x());
  out.add(mid + h * t);
  if (h > 0.0) out.add(mid - h * t);
  return out;
}

}  // namespace echoloc
