#include "geometry/junction.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/distances.h"

namespace echoloc {
namespace {

struct Leaving {
  double angle;
  bool free_ccw;  // the wall reflects into the sector counter-clockwise from it
  bool free_cw;   // ... and into the one clockwise from it
};

std::vector<Leaving> leaving(const Eigen::Vector2d& p, std::span<const Target> planes) {
  std::vector<Leaving> out;
  for (const Target& w : planes) {
    if (w.type != TargetType::Plane || point_segment_distance(p, w.a, w.b) > kJunctionTolerance) continue;
    const bool left = w.free_side != FreeSide::Right, right = w.free_side != FreeSide::Left;
    // Leaving towards b the wall runs along a->b: its left is counter-clockwise from it.
    // Leaving towards a it runs against a->b: its left (of a->b) is clockwise from it.
    for (const auto& [end, along] : {std::pair{w.b, true}, std::pair{w.a, false}}) {
      const Eigen::Vector2d d = end - p;
      if (d.norm() <= kJunctionTolerance) continue;
      out.push_back({std::atan2(d.y(), d.x()), along ? left : right, along ? right : left});
    }
  }
  std::sort(out.begin(), out.end(), [](const Leaving& a, const Leaving& b) { return a.angle < b.angle; });
  return out;
}

}  // namespace

std::vector<JunctionSector> junction_sectors(const Eigen::Vector2d& p, std::span<const Target> planes) {
  const std::vector<Leaving> dirs = leaving(p, planes);
  std::vector<JunctionSector> out;
  if (dirs.size() < 2) return out;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const Leaving& from = dirs[k];
    const Leaving& to = dirs[(k + 1) % dirs.size()];
    double span = to.angle - from.angle;
    if (k + 1 == dirs.size()) span += 2.0 * std::numbers::pi;
    if (span < 1e-6) continue;  // two walls leaving the same way
    out.push_back({{{std::cos(from.angle), std::sin(from.angle)}, {std::cos(to.angle), std::sin(to.angle)}},
                   span,
                   from.free_ccw && to.free_cw});
  }
  return out;
}

int junction_degree(const Eigen::Vector2d& p, std::span<const Target> planes) {
  return static_cast<int>(leaving(p, planes).size());
}

}  // namespace echoloc
