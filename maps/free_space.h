#pragma once
// Free space of a map made of closed wall polygons (rooms counter-clockwise, obstacles
// clockwise, as maps/derive.h's polygon_walls draws them): a point is free when a ray from it
// crosses the walls an odd number of times (inside the outer boundary, outside every obstacle)
// and it keeps a clearance from every wall and cylinder. Used to draw robot poses for
// simulation and tests.
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/pose2.h"
#include "maps/feature_map.h"

namespace echoloc {

bool is_free(const FeatureMap& map, const Eigen::Vector2d& p, double clearance);

// A pose drawn uniformly over the map's free space (heading uniform too). Throws InputError if
// `attempts` draws in the bounding box find no free point (an open or tiny map).
Pose2 random_free_pose(const FeatureMap& map, std::mt19937_64& rng, double clearance = 0.45, int attempts = 100000);

// True if every wall's two ends meet another wall's end (within `tolerance`): the walls form
// closed polygons, and is_free's crossing rule means inside and outside. Maps extracted from
// scans usually leave gaps.
bool walls_closed(const FeatureMap& map, double tolerance = 0.01);

// is_free at the centre of every cell of a grid: cell (i, j) is the square of side `cell` at
// origin + (i, j) * cell, row-major (index j * nx + i). The same rule as is_free, rasterised:
// crossings are counted once per row, and every wall and cylinder blocks the cells whose centres
// lie within `clearance` of it, so a large map costs rows x features + cells near walls instead
// of cells x features.
struct FreeGrid {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell = 0.1;
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> free;  // 1 = free

  Eigen::Vector2d centre(int i, int j) const { return origin + cell * Eigen::Vector2d(i + 0.5, j + 0.5); }
  bool at(int i, int j) const { return i >= 0 && j >= 0 && i < nx && j < ny && free[std::size_t(j) * nx + i]; }
};

// The grid of cells of side `cell` covering `box`. With `inside` false the crossing rule is
// skipped: every cell clear of the walls is free (for maps whose walls do not close, such as
// maps extracted from scans). Throws ConfigError for a non-positive cell, a negative clearance
// or more than `max_cells` cells.
FreeGrid free_grid(const FeatureMap& map, const Eigen::AlignedBox2d& box, double cell, double clearance,
                   bool inside = true, std::size_t max_cells = 200000000);

}  // namespace echoloc
