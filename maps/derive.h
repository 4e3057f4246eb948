#pragma once
// Corners and edges derived from walls (`echoloc map derive`): wherever walls meet, a free
// sector under 180 degrees makes a concave corner and one over 180 degrees a convex edge; the
// free end of a wall is an edge. Walls drawn as polygons with free_side set (free space on the
// left for a room traversed counter-clockwise, on the right for a pillar) derive exactly;
// two-sided walls meeting at a point give both a corner and an edge, as a thin wall does.
#include "maps/feature_map.h"

namespace echoloc {

// The map with the derived corners and edges appended (points already present within 1 cm of
// the same type are kept, not duplicated).
FeatureMap derive_corners_and_edges(const FeatureMap& map);

// Walls along a closed polygon, free space on the left of each edge (counter-clockwise
// vertices: a room, free inside; clockwise: an obstacle, free outside).
std::vector<Feature> polygon_walls(const std::vector<Eigen::Vector2d>& vertices);

}  // namespace echoloc
