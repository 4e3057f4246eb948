#pragma once
// Feature maps from occupancy grids (`echoloc map extract --grid`): the walls, corners, edges
// and pillars of a map_server grid (maps/grid.h), by scanning the grid with a virtual laser from
// its free space and extracting the scans as a laser log is extracted (maps/extract.h), so that
// walls, their free side, junctions, corners, edges and pillars follow the same rules.
//
//  1. Speckle: 8-connected occupied blobs of at most max_speckle_area are cleared (to free if
//     they touch free space, else unknown).
//  2. Poses: the grid is cut into blocks pose_spacing wide; in each, the free cell farthest from
//     any occupied or unknown cell (a chamfer distance transform) is a laser pose, if at least
//     min_clearance from them. So every room and corridor wider than 2 min_clearance is
//     scanned from inside, the narrow ones from their middle.
//  3. Scans: from each pose, beams every beam_step over the full circle walk the grid (Amanatides
//     and Woo's traversal). A beam entering an occupied cell returns the point where it enters
//     (on the occupied/free boundary, where a sonar would reflect), and so does one entering an
//     unknown cell beside an occupied one (the unseen inside of a wall, or a gap in a wall that
//     SLAM drew dotted); one entering other unknown cells (the frontier), leaving the grid or
//     going beyond max_range returns nothing (a gap).
//  4. Extraction (maps/extract.h), its tolerances raised to the grid's staircase: a wall drawn in
//     cells of side s returns points up to s / 2 off its line, so split and merge tolerances are
//     at least 0.6 s, duplicate_distance 1.5 s, break_distance 2 s, fit_distance s. A wall seen
//     from its free side reflects there (free_side); walls, pillars and junctions as extracted
//     from a laser log; walls and pillars seen from fewer than min_scans (min_cylinder_scans)
//     poses and walls shorter than min_wall_length are dropped, which drops laser spurs (thin
//     short occupied streaks) with the speckle.
//  5. Frontier edges: a free wall end next to the frontier (an unknown cell beside a free one,
//     within frontier_distance) is where the map stopped, not where the wall stops; its edge is
//     dropped.
//  6. Coverage: the occupied cells beside a free cell (4-neighbours: the boundary a wall should
//     explain) whose centre lies within one cell (resolution) of a plane or a cylinder's circle.
//  7. Free space: the cells (after step 1) go with the map (FeatureMap::free_space): free, the
//     ground the robot can stand on; occupied, walls it cannot pass; unknown, ground the map
//     never saw.
#include <cstddef>
#include <numbers>

#include "maps/extract.h"
#include "maps/grid.h"

namespace echoloc {

struct GridExtractConfig {
  static constexpr double kDeg = std::numbers::pi / 180.0;
  // Step 1, square metres: 4 cells at 0.05 m, 1 at 0.1 m; a pillar a sonar resolves (0.1 m radius,
  // 0.03 m^2) is three times larger.
  double max_speckle_area = 0.01;
  double pose_spacing = 1.0;        // step 2, metres
  double min_clearance = 0.25;      // metres: a robot's radius
  double beam_step = 0.5 * kDeg;    // step 3: 0.09 m between beams at 10 m, under two cells of 0.05 m
  double max_range = 10.0;          // metres
  double frontier_distance = 0.30;  // step 5, metres
  ExtractConfig extract;            // step 4, before the tolerances are raised to the resolution

  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

struct GridExtractStats {
  std::size_t speckle_blobs = 0, speckle_cells = 0;   // step 1
  std::size_t poses = 0;                              // step 2
  std::size_t frontier_edges = 0;                     // step 5: dropped
  std::size_t boundary_cells = 0, covered_cells = 0;  // step 6
  ExtractStats extract;                               // step 4

  double coverage() const { return boundary_cells ? double(covered_cells) / double(boundary_cells) : 0.0; }
};

struct GridExtraction {
  FeatureMap map;
  GridExtractStats stats;
  ExtractConfig used;  // the extraction's config after step 4's scaling
};

// Throws ConfigError for an invalid config, InputError if the grid has no free cell far enough
// from walls to scan from.
GridExtraction extract_grid(const OccupancyGrid& grid, const GridExtractConfig& config = {});

// The virtual scans of steps 1-3 in the map frame (for drawing the points under a map).
std::vector<ScanPoints> grid_scans(const OccupancyGrid& grid, const GridExtractConfig& config = {});

// The share of the grid's boundary cells (step 6) within `distance` of a plane or cylinder of
// `map`: (boundary cells, covered cells).
std::pair<std::size_t, std::size_t> boundary_coverage(const OccupancyGrid& grid, const FeatureMap& map,
                                                      double distance);

// The grid of a feature map (`echoloc map rasterize`): cells of side `resolution` over the
// map's box grown by `margin`; a cell is occupied if its centre lies behind a one-sided plane by
// 0 to 1 cell (so the free side sees the cells' face within half a cell of the wall), within half
// a cell of a two-sided plane, or inside a cylinder grown by half a cell; else free if its
// centre is in the map's free space (the map's own, FeatureMap::free_space, if it has one; else
// maps/free_space.h: inside the walls if they close, else every cell not occupied), unknown
// otherwise. Throws ConfigError for a non-positive resolution or
// more than max_cells cells.
OccupancyGrid rasterize(const FeatureMap& map, double resolution, double margin = 1.0,
                        std::size_t max_cells = GridLimits{}.max_cells);

}  // namespace echoloc
