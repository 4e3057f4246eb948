#include "maps/extract.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>

#include "geometry/distances.h"
#include "geometry/errors.h"
#include "geometry/junction.h"
#include "maps/derive.h"
#include "maps/point_evidence.h"
#include "maps/segment_grid.h"
#include "maps/wall_index.h"
#include "maps/wall_merge.h"

namespace echoloc {
namespace {

// Step 6: the derived map without the edges at free wall ends that too few scans saw end
// there, with the corners and edges seen in min_point_scans scans that it lacks.
FeatureMap with_point_features(const FeatureMap& derived, const PointEvidence& corners, const PointEvidence& edges,
                               const ExtractConfig& c) {
  std::vector<Target> walls;
  for (const Feature& f : derived.features)
    if (f.target.type == TargetType::Plane) walls.push_back(f.target);
  FeatureMap out{derived.name, {}};
  for (const Feature& f : derived.features) {
    const bool free_end = f.target.type == TargetType::Edge && junction_degree(f.target.a, walls) == 1;
    if (!free_end || edges.scans_near(f.target.a) >= c.min_jamb_scans) out.features.push_back(f);
  }
  auto near_one = [&](TargetType type, const Eigen::Vector2d& p) {
    for (const Feature& f : out.features)
      if (f.target.type == type && (f.target.a - p).norm() <= c.point_distance) return true;
    return false;
  };
  for (const auto& [type, evidence] : {std::pair{TargetType::Corner, &corners}, std::pair{TargetType::Edge, &edges}})
    for (const PointEvidence::Cluster& k : evidence->clusters())
      if (int(k.scans.size()) >= c.min_point_scans && !near_one(type, k.mean))
        out.features.push_back({type == TargetType::Corner ? Target::corner(k.mean) : Target::edge(k.mean), {}});
  return out;
}

struct Cylinder {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0, weight = 0.0;
  std::vector<int> scans;
};

// Step 7: one circle detection into the nearest cylinder within cylinder_distance, or a new one.
void add_circle(std::vector<Cylinder>& cylinders, SegmentGrid& grid, const CircleFit& circle, int scan,
                const ExtractConfig& c) {
  int best = -1;
  double best_d = c.cylinder_distance;
  grid.visit(Eigen::AlignedBox2d(circle.centre, circle.centre), [&](int k) {
    const double d = (cylinders[k].centre - circle.centre).norm();
    if (d <= best_d) best_d = d, best = k;
  });
  if (best < 0) {
    best = static_cast<int>(cylinders.size());
    cylinders.push_back({});
    grid.insert_box(best, Eigen::AlignedBox2d(circle.centre, circle.centre));
  }
  Cylinder& cyl = cylinders[best];
  cyl.centre = (cyl.centre * cyl.weight + circle.centre) / (cyl.weight + 1.0);
  cyl.radius = (cyl.radius * cyl.weight + circle.radius) / (cyl.weight + 1.0);
  cyl.weight += 1.0;
  if (cyl.scans.empty() || cyl.scans.back() != scan) cyl.scans.push_back(scan);
}

// Step 8: points within fit_distance of a wall or cylinder of the map.
std::size_t explained_points(std::span<const ScanPoints> scans, const FeatureMap& map, double tolerance) {
  const WallIndex index(map, kExtractCell);
  std::size_t explained = 0;
  for (const ScanPoints& scan : scans)
    for (const Eigen::Vector2d& p : scan.points) explained += index.near(p, tolerance);
  return explained;
}

}  // namespace

void ExtractConfig::validate() const {
  scan.validate();
  auto require = [](bool ok, const char* what) {
    if (!ok) throw ConfigError(std::string("extract: ") + what);
  };
  require(merge_angle > 0.0 && merge_angle < std::numbers::pi / 4, "merge_angle must be in (0, 45) degrees");
  require(merge_distance > 0.0, "merge_distance must be > 0");
  require(merge_gap >= 0.0, "merge_gap must be >= 0");
  require(duplicate_distance >= merge_distance, "duplicate_distance must be >= merge_distance");
  require(min_scans >= 1 && min_cylinder_scans >= 1, "min_scans and min_cylinder_scans must be >= 1");
  require(min_wall_length >= 0.0, "min_wall_length must be >= 0");
  require(both_sides >= 0.0 && both_sides <= 0.5, "both_sides must be in [0, 0.5]");
  require(junction_distance >= 0.0, "junction_distance must be >= 0");
  require(min_junction_angle > 0.0 && min_junction_angle <= std::numbers::pi / 2,
          "min_junction_angle must be in (0, 90] degrees");
  require(cylinder_distance > 0.0, "cylinder_distance must be > 0");
  require(min_jamb_scans >= 0 && min_point_scans >= 1, "min_jamb_scans >= 0 and min_point_scans >= 1 required");
  require(point_distance > 0.0 && point_distance < kExtractCell, "point_distance must be in (0, 1) metres");
  require(fit_distance > 0.0, "fit_distance must be > 0");
}

namespace {

// Step 2 for one piece p: merged into the nearest wall it continues (the grid grown with it),
// else the start of a wall.
void add_piece(std::vector<WallEstimate>& walls, SegmentGrid& wall_grid, const WallEstimate& p,
               const ExtractConfig& c) {
  const double reach = c.merge_gap + c.merge_distance;
  int best = -1;
  double best_d = 0.0;
  std::optional<WallEstimate> best_wall;
  wall_grid.visit(grown(p.box(), reach), [&](int i) {
    if (i == best) return;
    std::optional<WallEstimate> m = merged(walls[i], p, c);
    const double d = m ? line_distance(0.5 * (p.a + p.b), walls[i].a, walls[i].direction()) : 0.0;
    if (m && (best < 0 || d < best_d)) best = i, best_d = d, best_wall = std::move(m);
  });
  if (best < 0) {
    best = static_cast<int>(walls.size());
    walls.push_back(p);
    wall_grid.insert_segment(best, p.a, p.b);
  } else {
    const WallEstimate old = walls[best];
    walls[best] = std::move(*best_wall);
    if ((walls[best].a - old.a).norm() > 1e-9) wall_grid.insert_segment(best, walls[best].a, old.a);
    if ((walls[best].b - old.b).norm() > 1e-9) wall_grid.insert_segment(best, old.b, walls[best].b);
  }
}

}  // namespace

Extraction extract_map(std::span<const ScanPoints> scans, const ExtractConfig& c) {
  c.validate();
  Extraction out;
  ExtractStats& stats = out.stats;
  std::vector<WallEstimate> walls;
  std::vector<Cylinder> cylinders;
  SegmentGrid wall_grid(kExtractCell), cylinder_grid(kExtractCell);
  PointEvidence corners_seen(c.point_distance), edges_seen(c.point_distance);

  for (int k = 0; k < int(scans.size()); ++k) {  // steps 1 and 2, scan by scan
    const ScanPoints& scan = scans[k];
    ++stats.scans;
    stats.points += scan.points.size();
    for (const ScanCluster& cluster : segment_scan(scan, c.scan)) {
      if (cluster.circle) {
        ++stats.circles;
        add_circle(cylinders, cylinder_grid, *cluster.circle, k, c);
      }
      if (!cluster.pieces.empty()) {  // vertices and free ends of surfaces, for step 6
        if (cluster.free_first) edges_seen.add(*cluster.free_first, k);
        if (cluster.free_last) edges_seen.add(*cluster.free_last, k);
        for (const ScanVertex& v : cluster.vertices) (v.concave ? corners_seen : edges_seen).add(v.point, k);
      }
      for (const LinePiece& piece : cluster.pieces) {
        ++stats.pieces;
        add_piece(walls, wall_grid, wall_of(piece, scan.origin((piece.first + piece.last) / 2), k), c);
      }
    }
  }
  consolidate(walls, c);

  std::vector<WallEstimate> kept;  // step 3
  for (WallEstimate& w : walls) {
    if (!w.alive) continue;
    ++stats.walls_merged;
    if (int(w.scans.size()) >= c.min_scans && (w.b - w.a).norm() >= c.min_wall_length) kept.push_back(std::move(w));
  }
  stats.walls_kept = kept.size();
  join_junctions(kept, c);

  FeatureMap walls_only;  // steps 4 and 6
  for (const WallEstimate& w : kept) walls_only.features.push_back({Target::plane(w.a, w.b, free_side(w, c)), {}});
  out.map = with_point_features(derive_corners_and_edges(walls_only), corners_seen, edges_seen, c);
  stats.cylinders_merged = cylinders.size();
  for (const Cylinder& cyl : cylinders)  // step 7
    if (int(cyl.scans.size()) >= c.min_cylinder_scans) {
      out.map.features.push_back({Target::cylinder(cyl.centre, cyl.radius), {}});
      ++stats.cylinders_kept;
    }
  stats.explained = explained_points(scans, out.map, c.fit_distance);  // step 8
  return out;
}

}  // namespace echoloc
