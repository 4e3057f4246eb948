#include "geometry/predicates.h"

#include <algorithm>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace echoloc::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;  // the one kernel
using Point = Kernel::Point_2;
using Segment = Kernel::Segment_2;

Point cgal(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

}  // namespace

int exact_orientation(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
  return static_cast<int>(CGAL::orientation(cgal(p), cgal(q), cgal(r)));
}

bool segments_intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                        const Eigen::Vector2d& d) {
  // Disjoint bounding boxes (exact comparisons) share no point.
  if (std::max(a.x(), b.x()) < std::min(c.x(), d.x()) || std::max(c.x(), d.x()) < std::min(a.x(), b.x()) ||
      std::max(a.y(), b.y()) < std::min(c.y(), d.y()) || std::max(c.y(), d.y()) < std::min(a.y(), b.y()))
    return false;
  return CGAL::do_intersect(Segment(cgal(a), cgal(b)), Segment(cgal(c), cgal(d)));
}

bool segment_within(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, double r) {
  if (a == b) return CGAL::squared_distance(cgal(a), cgal(c)) < r * r;
  return CGAL::squared_distance(Segment(cgal(a), cgal(b)), cgal(c)) < r * r;
}

}  // namespace echoloc::detail
