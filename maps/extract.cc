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

namespace echoloc {
namespace {

constexpr double kCell = 1.0;  // metres, grid cell for neighbour queries

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

// A wall being built: the moments of its points, its extent on the fitted line (a -> b), the
// scans that saw it and from which side of a -> b their pieces were seen.
struct Wall {
  Moments m;
  Eigen::Vector2d a, b;
  std::vector<int> scans;  // sorted
  int left = 0, right = 0;
  bool alive = true;

  Eigen::Vector2d direction() const { return (b - a).normalized(); }
  Eigen::AlignedBox2d box() const { return Eigen::AlignedBox2d(a.cwiseMin(b), a.cwiseMax(b)); }
};

Wall wall_of(const LinePiece& piece, const Eigen::Vector2d& origin, int scan) {
  Wall w{piece.moments, piece.a, piece.b, {scan}, 0, 0, true};
  (cross(w.b - w.a, origin - w.a) > 0.0 ? w.left : w.right) = 1;
  return w;
}

// +1: seen from the left of a -> b (mostly), -1: from the right, 0: as much from both.
int side_of(const Wall& w) { return (w.left > w.right) - (w.right > w.left); }

// Step 2: w and p merged, if they are seen from the same side, collinear, overlap or nearly
// touch, and refit well; or if they are parallel duplicates (one wall seen from poses a few
// centimetres apart): overlapping over half the shorter one, within duplicate_distance.
std::optional<Wall> merged(const Wall& w, const Wall& p, const ExtractConfig& c) {
  const Eigen::Vector2d dw = w.direction(), dp = p.direction();
  if (std::abs(cross(dw, dp)) > std::sin(c.merge_angle)) return std::nullopt;
  const bool same_way = dp.dot(dw) > 0.0;
  if (side_of(w) * side_of(p) * (same_way ? 1 : -1) < 0) return std::nullopt;
  const double length = (w.b - w.a).norm();
  const double ta = (p.a - w.a).dot(dw), tb = (p.b - w.a).dot(dw);
  const double lo_p = std::min(ta, tb), hi_p = std::max(ta, tb);
  if (lo_p - length > c.merge_gap || -hi_p > c.merge_gap) return std::nullopt;
  const double overlap = std::min(length, hi_p) - std::max(0.0, lo_p);
  const bool duplicate = overlap >= 0.5 * std::min(length, hi_p - lo_p);
  const double tolerance = duplicate ? c.duplicate_distance : c.merge_distance;
  if (line_distance(p.a, w.a, dw) > tolerance || line_distance(p.b, w.a, dw) > tolerance) return std::nullopt;

  Wall out = w;
  out.m.merge(p.m);
  Eigen::Vector2d d = out.m.direction();
  if (d.dot(dw) < 0.0) d = -d;
  double lo = 0.0, hi = 0.0;
  bool first = true;
  for (const Eigen::Vector2d& e : {w.a, w.b, p.a, p.b}) {
    if (line_distance(e, out.m.mean, d) > tolerance) return std::nullopt;
    const double t = (e - out.m.mean).dot(d);
    lo = first ? t : std::min(lo, t);
    hi = first ? t : std::max(hi, t);
    first = false;
  }
  out.a = out.m.mean + lo * d;
  out.b = out.m.mean + hi * d;
  out.left += same_way ? p.left : p.right;
  out.right += same_way ? p.right : p.left;
  out.scans.clear();
  std::set_union(w.scans.begin(), w.scans.end(), p.scans.begin(), p.scans.end(), std::back_inserter(out.scans));
  return out;
}

Eigen::AlignedBox2d grown(Eigen::AlignedBox2d box, double by) {
  box.min().array() -= by;
  box.max().array() += by;
  return box;
}

// Step 2, second half: merge walls with one another, largest first, until none merge.
void consolidate(std::vector<Wall>& walls, const ExtractConfig& c) {
  const double reach = c.merge_gap + c.merge_distance;
  for (int pass = 0; pass < 20; ++pass) {
    SegmentGrid grid(kCell);
    std::vector<int> order;
    for (int i = 0; i < int(walls.size()); ++i)
      if (walls[i].alive) {
        grid.insert_segment(i, walls[i].a, walls[i].b);
        order.push_back(i);
      }
    std::sort(order.begin(), order.end(), [&](int i, int j) { return walls[i].m.n > walls[j].m.n; });
    std::vector<int> seen(walls.size(), -1);
    bool changed = false;
    for (int i : order) {
      if (!walls[i].alive) continue;
      std::vector<int> near;
      grid.visit(grown(walls[i].box(), reach), [&](int j) {
        if (j != i && walls[j].alive && seen[j] != i) near.push_back(j), seen[j] = i;
      });
      for (int j : near) {
        if (!walls[j].alive) continue;
        if (std::optional<Wall> m = merged(walls[i], walls[j], c)) {
          walls[i] = std::move(*m);
          walls[j].alive = false;
          changed = true;
        }
      }
      grid.insert_segment(i, walls[i].a, walls[i].b);
    }
    if (!changed) break;
  }
}

FreeSide free_side(const Wall& w, const ExtractConfig& c) {
  const double total = w.left + w.right;
  if (std::min(w.left, w.right) >= std::max(1.0, c.both_sides * total)) return FreeSide::Both;
  return w.left >= w.right ? FreeSide::Left : FreeSide::Right;
}

// Step 5: join wall ends at junctions, nearest first.
void join_junctions(std::vector<Wall>& walls, const ExtractConfig& c) {
  SegmentGrid grid(kCell);
  for (int i = 0; i < int(walls.size()); ++i) grid.insert_segment(i, walls[i].a, walls[i].b);
  struct Snap {
    double distance;
    int wall, end, other;
    Eigen::Vector2d x;
  };
  std::vector<Snap> snaps;
  auto end_of = [&](int w, int e) -> Eigen::Vector2d& { return e == 0 ? walls[w].a : walls[w].b; };
  for (int w = 0; w < int(walls.size()); ++w) {
    const Eigen::Vector2d dw = walls[w].direction();
    for (int e = 0; e < 2; ++e) {
      const Eigen::Vector2d p = end_of(w, e);
      std::vector<int> near;
      grid.visit(grown(Eigen::AlignedBox2d(p, p), c.junction_distance), [&](int v) { near.push_back(v); });
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
      for (int v : near) {
        if (v == w) continue;
        const Eigen::Vector2d dv = walls[v].direction();
        const double s = cross(dw, dv);
        if (std::abs(s) < std::sin(c.min_junction_angle)) continue;
        const Eigen::Vector2d x = walls[w].a + dw * (cross(walls[v].a - walls[w].a, dv) / s);
        const double distance = (x - p).norm();
        if (distance <= c.junction_distance && point_segment_distance(x, walls[v].a, walls[v].b) <= c.junction_distance)
          snaps.push_back({distance, w, e, v, x});
      }
    }
  }
  std::sort(snaps.begin(), snaps.end(), [](const Snap& a, const Snap& b) { return a.distance < b.distance; });
  std::vector<std::uint8_t> done(2 * walls.size(), 0);
  auto move_end = [&](int w, int e, const Eigen::Vector2d& x) {
    const Eigen::Vector2d other = end_of(w, 1 - e);
    // Never let a junction shrink a wall to less than half its length.
    if ((x - other).norm() < 0.5 * (end_of(w, e) - other).norm()) return false;
    end_of(w, e) = x;
    done[2 * w + e] = 1;
    return true;
  };
  for (const Snap& s : snaps) {
    if (done[2 * s.wall + s.end] || !move_end(s.wall, s.end, s.x)) continue;
    const int e = (walls[s.other].a - s.x).norm() <= (walls[s.other].b - s.x).norm() ? 0 : 1;
    if (!done[2 * s.other + e] && (end_of(s.other, e) - s.x).norm() <= c.junction_distance) move_end(s.other, e, s.x);
  }
}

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
  SegmentGrid grid(kCell);
  for (int i = 0; i < int(map.features.size()); ++i) {
    const Target& t = map.features[i].target;
    if (t.type == TargetType::Plane) grid.insert_segment(i, t.a, t.b);
    if (t.type == TargetType::Cylinder) grid.insert_box(i, grown(Eigen::AlignedBox2d(t.a, t.a), t.radius));
  }
  std::size_t explained = 0;
  for (const ScanPoints& scan : scans)
    for (const Eigen::Vector2d& p : scan.points) {
      bool hit = false;
      grid.visit(Eigen::AlignedBox2d(p, p), [&](int i) {
        if (hit) return;
        const Target& t = map.features[i].target;
        const double d = t.type == TargetType::Plane ? point_segment_distance(p, t.a, t.b)
                                                     : std::abs((p - t.a).norm() - t.radius);
        hit = d <= tolerance;
      });
      explained += hit;
    }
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
  require(min_junction_angle > 0.0 && min_junction_angle <= std::numbers::pi / 2, "min_junction_angle must be in (0, 90] degrees");
  require(cylinder_distance > 0.0, "cylinder_distance must be > 0");
  require(min_jamb_scans >= 0 && min_point_scans >= 1, "min_jamb_scans >= 0 and min_point_scans >= 1 required");
  require(point_distance > 0.0 && point_distance < kCell, "point_distance must be in (0, 1) metres");
  require(fit_distance > 0.0, "fit_distance must be > 0");
}

Extraction extract_map(std::span<const ScanPoints> scans, const ExtractConfig& c) {
  c.validate();
  Extraction out;
  ExtractStats& stats = out.stats;
  std::vector<Wall> walls;
  std::vector<Cylinder> cylinders;
  SegmentGrid wall_grid(kCell), cylinder_grid(kCell);
  PointEvidence corners_seen(c.point_distance), edges_seen(c.point_distance);
  const double reach = c.merge_gap + c.merge_distance;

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
        const Wall p = wall_of(piece, scan.origin((piece.first + piece.last) / 2), k);
        int best = -1;
        double best_d = 0.0;
        std::optional<Wall> best_wall;
        wall_grid.visit(grown(p.box(), reach), [&](int i) {
          if (i == best) return;
          std::optional<Wall> m = merged(walls[i], p, c);
          const double d = m ? line_distance(0.5 * (p.a + p.b), walls[i].a, walls[i].direction()) : 0.0;
          if (m && (best < 0 || d < best_d)) best = i, best_d = d, best_wall = std::move(m);
        });
        if (best < 0) {
          best = static_cast<int>(walls.size());
          walls.push_back(p);
          wall_grid.insert_segment(best, p.a, p.b);
        } else {
          const Wall old = walls[best];
          walls[best] = std::move(*best_wall);
          if ((walls[best].a - old.a).norm() > 1e-9) wall_grid.insert_segment(best, walls[best].a, old.a);
          if ((walls[best].b - old.b).norm() > 1e-9) wall_grid.insert_segment(best, old.b, walls[best].b);
        }
      }
    }
  }
  consolidate(walls, c);

  std::vector<Wall> kept;  // step 3
  for (Wall& w : walls) {
    if (!w.alive) continue;
    ++stats.walls_merged;
    if (int(w.scans.size()) >= c.min_scans && (w.b - w.a).norm() >= c.min_wall_length) kept.push_back(std::move(w));
  }
  stats.walls_kept = kept.size();
  join_junctions(kept, c);

  FeatureMap walls_only;  // steps 4 and 6
  for (const Wall& w : kept) walls_only.features.push_back({Target::plane(w.a, w.b, free_side(w, c)), {}});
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
