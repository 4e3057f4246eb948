#pragma once
// Where walls meet: the sectors around a junction point between the planes that end at (or
// pass through) it. A sector is free when both walls bounding it reflect into it (their free
// sides face it). A free sector under 180 degrees makes the point a concave corner seen from
// inside that sector; one over 180 degrees makes it a convex edge.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "geometry/target.h"

namespace echoloc {

struct JunctionSector {
  Sector sector;  // counter-clockwise from one wall to the next
  double span;    // radians, in (0, 2 pi]
  bool free;
};

inline constexpr double kJunctionTolerance = 0.01;  // walls meet within 1 cm

// `planes` may hold any targets; those that are not planes within kJunctionTolerance of p are
// ignored. Fewer than two wall directions give no sectors.
std::vector<JunctionSector> junction_sectors(const Eigen::Vector2d& p, std::span<const Target> planes);

// Number of wall directions leaving p (1 for the free end of a wall).
int junction_degree(const Eigen::Vector2d& p, std::span<const Target> planes);

}  // namespace echoloc
