#pragma once
// One range scan cut into structure: clusters of neighbouring points, the straight pieces in
// each cluster, the vertices where pieces meet, the free ends of surfaces and circular arcs.
// Shared by map extraction (maps/extract.h) and the pseudo-sonar (data/pseudo_sonar.h).
//
//  1. Clusters (adaptive breakpoints, Borges and Aldon 2004): consecutive points p_i, p_i+1
//     stay in one cluster unless |p_i+1 - p_i| > break_distance + r_i sin(dphi) / sin(lambda -
//     dphi), r_i the range of p_i and dphi the angle between the two beams: the widest gap a
//     surface seen at lambda = break_angle or more from the beam leaves (dphi >= lambda always
//     breaks). Missing returns between two points (ScanPoints::after_gap) break too.
//  2. Pieces (split-and-merge, iterative end-point fit): a cluster is split recursively at the
//     point farthest from the chord between its ends while that distance exceeds
//     split_tolerance; each piece is refitted by total least squares (maps/fit.h), adjacent
//     pieces whose union still fits within split_tolerance merge, and end points farther than
//     split_tolerance from the refit are trimmed. Pieces with fewer than min_points points or
//     shorter than min_length are dropped (their points stay unexplained).
//  3. Vertices: where consecutive pieces of a cluster turn by min_turn or more, the intersection
//     of their lines (if within max_vertex_gap of both pieces). In counter-clockwise beam order
//     a left turn is a concave corner (seen from inside), a right turn a convex edge.
//  4. Free ends: a cluster end whose neighbouring beam returned nothing or hit a surface
//     farther away (by more than break_distance) is the near side of a depth discontinuity:
//     the surface really ends there (a door jamb, the end of a wall), between the last beam
//     that hit it and the next one. If a piece reaches that end, the free end is put on the
//     piece's line half a beam step beyond the last point (at most max_vertex_gap beyond). The
//     first and last points of the scan are free ends only if beams without a return lie
//     beyond them (otherwise the field of view ends there, not the surface).
//  5. Circles: a cluster of min_circle_points or more, spanning at most 2 max_radius, that a
//     circle fits within circle_tolerance (radius in [min_radius, max_radius], centre beyond the
//     arc from the sensor) better than a line (line rms over twice the circle rms, some point
//     beyond split_tolerance of the line): a pillar, a bin or a leg. It gets no pieces.
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "maps/fit.h"

namespace echoloc {

struct ScanLinesConfig {
  static constexpr double kDeg = std::numbers::pi / 180.0;
  double break_distance = 0.10;      // metres
  double break_angle = 10.0 * kDeg;  // lambda
  double split_tolerance = 0.04;     // metres: laser noise (1 cm) and wall texture
  int min_points = 5;
  double min_length = 0.20;       // metres
  double min_turn = 30.0 * kDeg;  // a vertex turns at least this much
  double max_vertex_gap = 0.30;   // metres
  int min_circle_points = 5;
  double min_radius = 0.05, max_radius = 0.60;  // metres
  double circle_tolerance = 0.015;              // metres, rms

  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

// The points of one scan, in beam order (counter-clockwise for a laser), in one frame.
struct ScanPoints {
  std::vector<Eigen::Vector2d> origins;  // where each point was sensed from; one entry: all
  std::vector<Eigen::Vector2d> points;
  // 1: beams without a return precede point i (may be empty); an extra last entry: they follow
  // the last point.
  std::vector<std::uint8_t> after_gap;

  const Eigen::Vector2d& origin(std::size_t i) const { return origins.size() == 1 ? origins[0] : origins[i]; }
  bool gap_before(std::size_t i) const { return i < after_gap.size() && after_gap[i]; }
};

struct LinePiece {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(),
                  b = Eigen::Vector2d::Zero();  // the first and last points' feet on the fitted line (beam order)
  Moments moments;
  int first = 0, last = 0;  // point indices, inclusive
};

struct ScanVertex {
  Eigen::Vector2d point;
  bool concave = false;  // a corner; false: a convex edge
};

struct ScanCluster {
  int first = 0, last = 0;  // point indices, inclusive
  std::vector<LinePiece> pieces;
  std::vector<ScanVertex> vertices;
  std::optional<CircleFit> circle;
  std::optional<Eigen::Vector2d> free_first, free_last;  // step 4: where the surface ends
};

std::vector<ScanCluster> segment_scan(const ScanPoints& scan, const ScanLinesConfig& config = {});

}  // namespace echoloc
