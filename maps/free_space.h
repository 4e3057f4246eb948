#pragma once
// Free space of a map made of closed wall polygons (rooms counter-clockwise, obstacles
// clockwise, as maps/derive.h's polygon_walls draws them): a point is free when a ray from it
// crosses the walls an odd number of times (inside the outer boundary, outside every obstacle)
// and it keeps a clearance from every wall and cylinder. Used to draw robot poses for
// simulation and tests.
#include <Eigen/Core>
#include <random>

#include "geometry/pose2.h"
#include "maps/feature_map.h"

namespace echoloc {

bool is_free(const FeatureMap& map, const Eigen::Vector2d& p, double clearance);

// A pose drawn uniformly over the map's free space (heading uniform too). Throws InputError if
// `attempts` draws in the bounding box find no free point (an open or tiny map).
Pose2 random_free_pose(const FeatureMap& map, std::mt19937_64& rng, double clearance = 0.45,
                       int attempts = 100000);

}  // namespace echoloc
