#pragma once
// Internal to relocation/align*.cc (and its tests): map features reduced to what alignment
// compares, the per-feature match test, the index over the global map (a uniform grid, and
// tables of global feature pairs sorted by their binary-constraint invariant) and step 3 of
// the search (matching all local features at a hypothesised pose). See relocation/align.h.
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/pose2.h"
#include "geometry/target.h"
#include "maps/feature_map.h"
#include "relocation/align.h"
#include "relocation/solution.h"

namespace echoloc::alignment {

// A feature as alignment sees it. Points (corners, edges) and cylinders are their position `a`
// (cylinder centre); planes are the segment a -> b with unit direction `dir`.
struct Item {
  TargetType type = TargetType::Corner;
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();
  double length = 0.0;
  double radius = 0.0;

  bool plane() const { return type == TargetType::Plane; }
  bool is_point_type() const { return type == TargetType::Corner || type == TargetType::Edge; }
  // Position used for spreads: the point, or the segment's midpoint.
  Eigen::Vector2d centre() const { return plane() ? Eigen::Vector2d(0.5 * (a + b)) : a; }
};

std::vector<Item> items_of(const FeatureMap& map);

// A rigid transform with its rotation kept as (cos, sin): the inner loops generate and apply
// many trial transforms, and Pose2 would pay a sine and a cosine on every use.
struct Rigid {
  double c = 1.0, s = 0.0;
  Eigen::Vector2d t = Eigen::Vector2d::Zero();

  static Rigid of(const Pose2& pose);
  Pose2 pose() const;
  Eigen::Vector2d rotate(const Eigen::Vector2d& v) const { return {c * v.x() - s * v.y(), s * v.x() + c * v.y()}; }
  Eigen::Vector2d apply(const Eigen::Vector2d& v) const { return rotate(v) + t; }
};

// The item moved by the transform (the item is given in the transform's frame).
Item transformed(const Item& item, const Rigid& transform);
Item transformed(const Item& item, const Pose2& pose);

// The match tolerances of AlignConfig, with the sines the tests need computed once.
struct Tolerances {
  explicit Tolerances(const AlignConfig& config);
  double position, radius, sin_angle;
  bool corner_matches_edge;
};

inline double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }
double distance(const Eigen::Vector2d& p, const Item& segment);  // point to segment
// Feature-to-feature distance: between points, point and segment, or two segments.
double distance(const Item& u, const Item& v);

// Types that may match (and radii, for cylinders).
inline bool compatible(const Item& local, const Item& global, const Tolerances& tolerances) {
  if (local.type == global.type) {
    return local.type != TargetType::Cylinder || std::abs(local.radius - global.radius) <= tolerances.radius;
  }
  return tolerances.corner_matches_edge && local.is_point_type() && global.is_point_type();
}

// How well the local item (already in the global frame) matches the global one: the point
// distance, or the perpendicular distance of the local plane's midpoint to the global line;
// negative if it does not match (incompatible, beyond tolerance, planes at an angle beyond
// angle_tolerance or not overlapping along the line).
double plane_match_score(const Item& local_in_global, const Item& global, double tolerance, double sin_angle);
inline double match_score(const Item& local_in_global, const Item& global, const Tolerances& tolerances) {
  if (!compatible(local_in_global, global, tolerances)) return -1.0;
  if (local_in_global.plane()) {
    return plane_match_score(local_in_global, global, tolerances.position, tolerances.sin_angle);
  }
  const double d2 = (local_in_global.a - global.a).squaredNorm();
  return d2 <= tolerances.position * tolerances.position ? std::sqrt(d2) : -1.0;
}

// The residual reported for a match: point distance, or the rms of the perpendicular distances
// of the local plane's two endpoints to the global line.
double match_residual(const Item& local_in_global, const Item& global);

// The invariants a pair of features (p, q) is compared by (the binary constraints), and the
// keys the pair tables are sorted by. With excess(s, x) the distance from a point x on the
// line of segment s to the segment:
// - point, point: key = |pq|;
// - point, plane (either order): key = distance from the point to the plane's line,
//   extra = excess of the point's foot on that line;
// - plane, plane (lines crossing at >= min_crossing_angle): key = excess of the lines'
//   intersection beyond p's segment, extra = beyond q's.
// A local plane lies within its global plane (up to tolerance), so a global pair's excesses
// can only be smaller than the local pair's; distances to lines are preserved.
struct PairKey {
  double key = 0.0, extra = 0.0;
};
PairKey pair_key(const Item& p, const Item& q);
double excess(const Item& segment, const Eigen::Vector2d& point_on_line);
Eigen::Vector2d line_intersection(const Item& u, const Item& v);

// One ordered pair (p, q) of global features.
struct GlobalPair {
  float key, extra;
  int p, q;
};

// The global map, indexed:
// - pair tables: every ordered pair (p, q) of global features within `pair_radius` of each
//   other (feature-to-feature distance), one table per (type of p, type of q), sorted by
//   pair_key(p, q).key, so the pairs meeting a local pair's distance constraint are one
//   binary search away (plane pairs crossing at less than `min_crossing_angle` are left out);
// - a grid storing every item in each cell that comes within `near` of it, so one cell holds
//   all candidates within `near` of any point inside it;
// - a bitmap of fine cells (near / 3 wide, fewer for huge maps) marking those within `near` of
//   some point item (corner, edge, cylinder): most local points tried at a wrong pose land in
//   an unmarked cell, one bit read instead of a grid cell's points.
class GlobalIndex {
 public:
  GlobalIndex(std::vector<Item> items, double pair_radius, double min_crossing_angle, double near, double min_cell);

  const std::vector<Item>& items() const { return items_; }
  std::span<const GlobalPair> pairs(TargetType p, TargetType q) const { return tables_[4 * int(p) + int(q)]; }

  // The cells meeting `box` as a range of [first, last] cell coordinates; `cell` lists items,
  // its points (corners, edges, cylinders) before its planes, each in item order.
  bool cell_range(const Eigen::AlignedBox2d& box, Eigen::Array2i& lo, Eigen::Array2i& hi) const;
  std::span<const int> cell(int ix, int iy) const { return items(iy * nx_ + ix, cell_start_, cell_start_, 1); }
  std::span<const int> cell_planes(int ix, int iy) const { return items(iy * nx_ + ix, cell_planes_, cell_start_, 1); }
  // All points within `near` of p (a superset): the points of p's cell.
  std::span<const int> near_points(const Eigen::Vector2d& p) const {
    const Eigen::Array2d f = (p - origin_).array() / cell_size_;
    if (!(f.x() >= 0.0 && f.y() >= 0.0 && f.x() < nx_ && f.y() < ny_)) return {};
    return items(int(f.y()) * nx_ + int(f.x()), cell_start_, cell_planes_, 0);
  }
  // False only if no point item lies within `near` of p (exact: every fine cell within near,
  // plus a micrometre for rounding, of a point item is marked).
  bool point_near(const Eigen::Vector2d& p) const {
    const Eigen::Array2d f = (p - mask_origin_).array() * mask_per_metre_;
    if (!(f.x() >= 0.0 && f.y() >= 0.0 && f.x() < mask_size_.x() && f.y() < mask_size_.y())) return false;
    const std::size_t k = std::size_t(int(f.y())) * std::size_t(mask_nx_) + std::size_t(int(f.x()));
    return (mask_[k >> 6] >> (k & 63)) & 1u;
  }

 private:
  void build_grid(double near, double min_cell);
  void build_pairs(double radius, double min_crossing_angle);
  void build_point_mask(double near);

  std::vector<Item> items_;
  // Grid in compressed rows: cell k holds cell_items_[cell_start_[k] .. cell_start_[k + 1]).
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double cell_size_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_, cell_items_;
  std::vector<int> cell_planes_;  // where cell k's planes start: its points end there
  // Cell k's items from first[k] to last[k + end_offset].
  std::span<const int> items(int k, const std::vector<int>& first, const std::vector<int>& last, int end_offset) const {
    return {cell_items_.data() + first[k], std::size_t(last[k + end_offset] - first[k])};
  }
  std::array<std::vector<GlobalPair>, 16> tables_;
  // The point bitmap, row-major, one bit per fine cell.
  Eigen::Vector2d mask_origin_ = Eigen::Vector2d::Zero();
  double mask_per_metre_ = 1.0;                        // 1 / the cell's width
  int mask_nx_ = 0;                                    // cells per row
  Eigen::Array2d mask_size_ = Eigen::Array2d::Zero();  // cells per row and per column, as doubles
  std::vector<std::uint64_t> mask_;
};

// Step 3: match every local feature at a pose. Holds scratch space, so one per thread.
class Matcher {
 public:
  Matcher(const GlobalIndex& global, const std::vector<Item>& local, const Tolerances& tolerances);

  // The one-to-one assignment at `pose`, nearest candidates first, sorted by local index, with
  // residual = match_score. Returns an empty assignment as soon as fewer than `needed` local
  // features can still find a candidate (the early exit that keeps wrong hypotheses cheap).
  // `known` (-1: none): local features known to match at `pose` (the pair that generated it),
  // tried last, so that a wrong pose's misses come first.
  std::vector<Match> match(const Rigid& pose, int needed, std::array<int, 2> known = {-1, -1});

 private:
  // Candidates for local item `local`: a point (item) at p, or a plane already moved.
  void point_candidates(int local, const Item& item, const Eigen::Vector2d& p);
  void plane_candidates(int local, const Item& moved);
  unsigned next_stamp();

  const GlobalIndex& global_;
  const std::vector<Item>& local_;
  const Tolerances tolerances_;
  // Points (one grid cell each) before planes (a box of cells), each farthest from the local
  // map's centre first: a hypothesis a little off misses there first, and matching stops.
  std::vector<int> order_;
  struct Candidate {
    double score;
    int local, global;
  };
  std::vector<Candidate> candidates_;
  // Stamps instead of clearing: seen_ dedupes grid cells, used_* make the assignment one-to-one.
  std::vector<unsigned> seen_, used_global_, used_local_;
  unsigned stamp_ = 0;
};

}  // namespace echoloc::alignment
