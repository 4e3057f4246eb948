#include "maps/wall_merge.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "geometry/distances.h"
#include "maps/segment_grid.h"

namespace echoloc {
namespace {

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

// +1: seen from the left of a -> b (mostly), -1: from the right, 0: as much from both.
int side_of(const WallEstimate& w) { return (w.left > w.right) - (w.right > w.left); }

}  // namespace

WallEstimate wall_of(const LinePiece& piece, const Eigen::Vector2d& origin, int scan) {
  WallEstimate w{piece.moments, piece.a, piece.b, {scan}, 0, 0, true};
  (cross(w.b - w.a, origin - w.a) > 0.0 ? w.left : w.right) = 1;
  return w;
}

std::optional<WallEstimate> merged(const WallEstimate& w, const WallEstimate& p, const ExtractConfig& c) {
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

  WallEstimate out = w;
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

void consolidate(std::vector<WallEstimate>& walls, const ExtractConfig& c) {
  const double reach = c.merge_gap + c.merge_distance;
  for (int pass = 0; pass < 20; ++pass) {
    SegmentGrid grid(kExtractCell);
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
        if (std::optional<WallEstimate> m = merged(walls[i], walls[j], c)) {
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

FreeSide free_side(const WallEstimate& w, const ExtractConfig& c) {
  const double total = w.left + w.right;
  if (std::min(w.left, w.right) >= std::max(1.0, c.both_sides * total)) return FreeSide::Both;
  return w.left >= w.right ? FreeSide::Left : FreeSide::Right;
}

void join_junctions(std::vector<WallEstimate>& walls, const ExtractConfig& c) {
  SegmentGrid grid(kExtractCell);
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

}  // namespace echoloc
