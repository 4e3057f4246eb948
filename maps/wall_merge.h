#pragma once
// Walls built from the straight pieces of many scans (maps/extract.h steps 2, 4 and 5): a wall
// keeps the moments of its points (maps/fit.h), its extent on the fitted line, the scans that
// saw it and from which side. Internal to maps/.
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "maps/extract.h"

namespace echoloc {

inline constexpr double kExtractCell = 1.0;  // metres, grid cell for neighbour queries

struct WallEstimate {
  Moments m;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  // extent, a -> b
  std::vector<int> scans;                                                    // sorted
  int left = 0, right = 0;  // pieces seen from the left / right of a -> b
  bool alive = true;

  Eigen::Vector2d direction() const { return (b - a).normalized(); }
  Eigen::AlignedBox2d box() const { return Eigen::AlignedBox2d(a.cwiseMin(b), a.cwiseMax(b)); }
};

// One piece of scan `scan`, seen from `origin`.
WallEstimate wall_of(const LinePiece& piece, const Eigen::Vector2d& origin, int scan);

// Step 2: w and p merged, if they are seen from the same side, collinear, overlap or nearly
// touch, and refit well; or if they are parallel duplicates (one wall seen from poses a few
// centimetres apart): overlapping over half the shorter one, within duplicate_distance.
std::optional<WallEstimate> merged(const WallEstimate& w, const WallEstimate& p, const ExtractConfig& c);

// Step 2, second half: merge walls with one another, largest first, until none merge.
void consolidate(std::vector<WallEstimate>& walls, const ExtractConfig& c);

// Step 4: the side the wall reflects on.
FreeSide free_side(const WallEstimate& w, const ExtractConfig& c);

// Step 5: join wall ends at junctions, nearest first.
void join_junctions(std::vector<WallEstimate>& walls, const ExtractConfig& c);

Eigen::AlignedBox2d grown(Eigen::AlignedBox2d box, double by);

}  // namespace echoloc
