#pragma once
// Feature maps extracted from range scans taken at known poses (`echoloc map extract`): the
// walls, corners, edges and pillars a sonar would hear, from laser logs of real buildings.
//
//  1. Each scan is cut into straight pieces and circular arcs (maps/scan_lines.h).
//  2. Pieces are merged across scans into walls: a piece joins the wall it is collinear with
//     (seen from the same side, directions within merge_angle, its ends within merge_distance
//     of the wall's line) and overlaps or nearly touches (a gap along the line under
//     merge_gap), if the refit of both (total least squares over the merged moments,
//     maps/fit.h) still passes within merge_distance of every end. Parallel pieces overlapping
//     over half the shorter one are duplicates of one wall (seen from poses a few centimetres
//     off) and merge within duplicate_distance. Then walls are merged with one another in the
//     same way until none merge (pieces that grew towards each other).
//  3. What is too small or too rarely seen to be structure is dropped: walls seen in fewer than
//     min_scans scans or shorter than min_wall_length (people, things moved, laser noise).
//  4. Each wall reflects on the side its scans saw it from (free_side); a wall seen from both
//     sides in at least both_sides of its scans reflects on both.
//  5. Junctions: a wall end within junction_distance of the point where its line meets another
//     wall's line (crossing at min_junction_angle or more, the point within junction_distance of
//     that wall) is moved there, and so is that wall's end if it is as close (an L); otherwise
//     the end meets the other wall's middle (a T). Nearest junctions first, each end once.
//  6. Corners (concave) and edges (convex, and free wall ends) are derived where the walls now
//     meet (maps/derive.h). The scans' own vertices and free ends (maps/scan_lines.h steps 3
//     and 4) are gathered too (maps/point_evidence.h, clusters of radius point_distance): a
//     free wall end stays an edge only if min_jamb_scans scans saw an edge there (a door jamb,
//     the end of a partition; other free ends only mark where the laser stopped seeing a
//     wall), and corners and edges seen in min_point_scans scans with no derived one within
//     point_distance are added (the corners of door recesses whose sides are too short to be
//     kept as walls, the edges of furniture).
//  7. Circle detections whose centres lie within cylinder_distance merge into a cylinder (mean
//     centre and radius); cylinders seen in fewer than min_cylinder_scans scans are dropped (a
//     walking person's legs move between scans, a pillar does not).
//  8. Fit: the share of the scans' points within fit_distance of a wall or cylinder.
#include <cstddef>
#include <numbers>
#include <span>
#include <string>

#include "maps/feature_map.h"
#include "maps/scan_lines.h"

namespace echoloc {

struct ExtractConfig {
  static constexpr double kDeg = std::numbers::pi / 180.0;
  ScanLinesConfig scan;              // step 1
  double merge_angle = 3.0 * kDeg;   // step 2
  double merge_distance = 0.06;      // metres
  double merge_gap = 0.25;           // metres: a doorway (0.8 m or more) stays open
  double duplicate_distance = 0.15;  // metres: parallel walls overlapping this close are one
  int min_scans = 3;                 // step 3
  double min_wall_length = 0.40;     // metres
  double both_sides = 0.10;          // step 4: share of a wall's scans
  double junction_distance = 0.30;   // step 5, metres
  double min_junction_angle = 30.0 * kDeg;
  double point_distance = 0.15;  // step 6, metres
  int min_jamb_scans = 2;        // (0: every free wall end is an edge)
  int min_point_scans = 3;
  double cylinder_distance = 0.10;  // step 7, metres
  int min_cylinder_scans = 4;
  double fit_distance = 0.05;  // step 8, metres

  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

struct ExtractStats {
  std::size_t scans = 0, points = 0;
  std::size_t pieces = 0, circles = 0;           // detections in single scans (step 1)
  std::size_t walls_merged = 0, walls_kept = 0;  // after step 2, after step 3
  std::size_t cylinders_merged = 0, cylinders_kept = 0;
  std::size_t explained = 0;  // points within fit_distance (step 8)

  double explained_fraction() const { return points ? double(explained) / double(points) : 0.0; }
};

struct Extraction {
  FeatureMap map;  // walls, then derived corners and edges, then cylinders
  ExtractStats stats;
};

Extraction extract_map(std::span<const ScanPoints> scans, const ExtractConfig& config = {});

}  // namespace echoloc
