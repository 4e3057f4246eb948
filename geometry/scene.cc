#include "geometry/scene.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "geometry/distances.h"
#include "geometry/junction.h"
#include "geometry/predicates.h"

namespace echoloc {
namespace {

constexpr double kEchoClearance = 0.01;  // the last 1 cm of an echo path is not tested
constexpr int kMaxCellsPerAxis = 1024;

// Liang-Barsky: does segment pq touch the closed box?
bool segment_touches_box(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::AlignedBox2d& box) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = q - p;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (p[k] < box.min()[k] || p[k] > box.max()[k]) return false;
      continue;
    }
    double ta = (box.min()[k] - p[k]) / d[k], tb = (box.max()[k] - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

Eigen::AlignedBox2d target_box(const Target& t) {
  Eigen::AlignedBox2d box(t.a);
  if (t.type == TargetType::Plane) box.extend(t.b);
  if (t.type == TargetType::Cylinder) {
    box.extend(t.a + Eigen::Vector2d::Constant(t.radius));
    box.extend(t.a - Eigen::Vector2d::Constant(t.radius));
  }
  return box;
}

// Directions from a point target, by sector: kSectors equal steps of a pseudo-angle in [0, 4)
// (monotone in the angle counter-clockwise from +x, no trigonometry: |y| / (|x| + |y|) in each
// quadrant), so a query finds its sector with one division.
constexpr int kSectors = 128;
constexpr double kViewRadius = 16.0;  // metres: paths longer than this take the exact test

double pseudo_angle(const Eigen::Vector2d& v) {
  const double p = std::abs(v.y()) / (std::abs(v.x()) + std::abs(v.y()));
  if (v.x() >= 0.0) return v.y() >= 0.0 ? p : 4.0 - p;
  return v.y() >= 0.0 ? 2.0 - p : 2.0 + p;
}
// The sector of pseudo-angle t (any real: wrapped).
int sector_at(double t) {
  const int k = static_cast<int>(std::floor(t * (kSectors / 4.0)));
  return ((k % kSectors) + kSectors) % kSectors;
}
int sector_of(const Eigen::Vector2d& v) { return sector_at(pseudo_angle(v)); }  // v non-zero
// The unit direction at pseudo-angle t in [0, 4].
Eigen::Vector2d direction_at(double t) {
  const int q = std::min(3, static_cast<int>(t));
  const double f = t - q;
  const Eigen::Vector2d d = q == 0   ? Eigen::Vector2d(1 - f, f)
                            : q == 1 ? Eigen::Vector2d(-f, 1 - f)
                            : q == 2 ? Eigen::Vector2d(-(1 - f), -f)
                                     : Eigen::Vector2d(f, -(1 - f));
  return d.normalized();
}
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
// Where the ray from the origin along unit u crosses segment ab well inside its ends: the
// distance, or infinity.
double ray_hit(const Eigen::Vector2d& u, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double denom = cross(u, b - a);
  if (std::abs(denom) < 1e-12) return std::numeric_limits<double>::infinity();
  const double t = cross(a, b - a) / denom, s = -cross(u, a) / denom;
  return t > 0.0 && s > 1e-9 && s < 1.0 - 1e-9 ? t : std::numeric_limits<double>::infinity();
}
float rounded_down(double x) {
  const float f = static_cast<float>(x);
  return f > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float rounded_up(double x) {
  const float f = static_cast<float>(x);
  return f < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

}  // namespace

// A uniform grid over the targets' bounding box; each cell lists the targets touching it
// (compressed rows: cell c holds items[start[c] .. start[c+1]) ).
struct Scene::Index {
  std::vector<Target> targets;
  Ground ground;
  Eigen::AlignedBox2d bounds;
  double cell = 1.0;
  int nx = 1, ny = 1;
  std::vector<int> start, items;
  int words_per_row = 1;
  std::vector<std::uint64_t> occupied;  // bit i % 64 of word (row j, i / 64): cell (i, j) holds a target
  // What a point target (corner, edge) sees, by sector of the direction from it: no wall or
  // cylinder comes nearer than clear[k] (a shorter path from the point is unoccluded), and a
  // wall spans the whole sector nearer than blocked[k] (a longer path is occluded). An echo
  // path of a point in between, and every other, takes the exact test. Conservative: rounded
  // outwards.
  struct PointView {
    std::array<float, kSectors> clear, blocked;
  };
  std::vector<int> view_of;  // per target: its index in views, or -1
  std::vector<PointView> views;

  int ix(double x) const { return clamped_cell((x - bounds.min().x()) / cell, nx); }
  int iy(double y) const { return clamped_cell((y - bounds.min().y()) / cell, ny); }
  // floor(f) clamped to [0, n) (NaN: 0): in range, truncation is the floor, and cheaper.
  static int clamped_cell(double f, int n) { return !(f >= 0.0) ? 0 : f >= n ? n - 1 : static_cast<int>(f); }
  Eigen::AlignedBox2d cell_box(int i, int j) const {
    const Eigen::Vector2d lo = bounds.min() + cell * Eigen::Vector2d(i, j);
    return {lo, lo + Eigen::Vector2d::Constant(cell)};
  }

  // Visits the cells of `box` (clipped to the grid) for which `keep(cell box)` holds.
  template <class Keep, class Visit>
  void for_cells(const Eigen::AlignedBox2d& box, Keep keep, Visit visit) const {
    if (!box.intersects(bounds)) return;
    const int i0 = ix(box.min().x()), i1 = ix(box.max().x());
    const int j0 = iy(box.min().y()), j1 = iy(box.max().y());
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (keep(cell_box(i, j))) visit(j * nx + i);
  }
  // As for_cells, over the cells that hold a target only (once built), in the same order:
  // most of a query's box is empty, and each row's empty cells are skipped 64 at a time
  // (`occupied`) before `keep` is asked.
  template <class Keep, class Visit>
  void for_full_cells(const Eigen::AlignedBox2d& box, Keep keep, Visit visit) const {
    if (!box.intersects(bounds)) return;
    const int i0 = ix(box.min().x()), i1 = ix(box.max().x());
    const int j0 = iy(box.min().y()), j1 = iy(box.max().y());
    for (int j = j0; j <= j1; ++j)
      for (int w = i0 / 64; w <= i1 / 64; ++w) {
        std::uint64_t bits = occupied[static_cast<std::size_t>(j) * words_per_row + w];
        if (w == i0 / 64) bits &= ~std::uint64_t{0} << (i0 % 64);
        if (w == i1 / 64 && i1 % 64 != 63) bits &= (std::uint64_t{1} << (i1 % 64 + 1)) - 1;
        for (; bits != 0; bits &= bits - 1) {
          const int i = 64 * w + std::countr_zero(bits);
          if (keep(cell_box(i, j))) visit(j * nx + i);
        }
      }
  }

  // Visits the cells the segment pq touches, column by column (each column's rows from the
  // segment's y-extent there), widened by a micrometre so that no cell it touches is lost to
  // rounding; until visit(cell) returns true. A segment's bounding box holds up to L^2 cells of
  // size 1 for a diagonal path of length L; the segment itself touches about 1.4 L + 2.
  template <class Visit>
  void for_cells_along(const Eigen::Vector2d& p, const Eigen::Vector2d& q, Visit visit) const {
    constexpr double eps = 1e-6;
    Eigen::AlignedBox2d box(p);
    box.extend(q);
    box.min().array() -= eps;
    box.max().array() += eps;
    if (!box.intersects(bounds)) return;
    const Eigen::Vector2d d = q - p;
    const bool steep = std::abs(d.x()) <= eps;  // within a micrometre of vertical: the box's rows
    const double slope = steep ? 0.0 : d.y() / d.x();
    for (int i = ix(box.min().x()), i1 = ix(box.max().x()); i <= i1; ++i) {
      double ylo = box.min().y(), yhi = box.max().y();
      if (!steep) {
        // The segment's y at the column's edges (clipped to its own x-extent), widened.
        const double x0 = bounds.min().x() + cell * i;
        const double xa = std::clamp(x0 - eps, box.min().x(), box.max().x());
        const double xb = std::clamp(x0 + cell + eps, box.min().x(), box.max().x());
        const double ya = p.y() + (xa - p.x()) * slope, yb = p.y() + (xb - p.x()) * slope;
        ylo = std::max(ylo, std::min(ya, yb) - eps);
        yhi = std::min(yhi, std::max(ya, yb) + eps);
      }
      for (int j = iy(ylo), j1 = iy(yhi); j <= j1; ++j)
        if (visit(j * nx + i)) return;
    }
  }

  void build() {
    bounds = Eigen::AlignedBox2d();
    for (const Target& t : targets) bounds.extend(target_box(t));
    if (targets.empty()) bounds = Eigen::AlignedBox2d(Eigen::Vector2d::Zero());
    bounds.min().array() -= 0.5;
    bounds.max().array() += 0.5;
    const Eigen::Vector2d size = bounds.sizes();
    cell = std::max({1.0, size.x() / kMaxCellsPerAxis, size.y() / kMaxCellsPerAxis});
    nx = std::max(1, static_cast<int>(std::ceil(size.x() / cell)));
    ny = std::max(1, static_cast<int>(std::ceil(size.y() / cell)));

    std::vector<std::pair<int, int>> entries;  // (cell, target)
    for (int k = 0; k < static_cast<int>(targets.size()); ++k) {
      const Target& t = targets[k];
      auto add = [&](int c) { entries.emplace_back(c, k); };
      if (t.type == TargetType::Plane) {
        for_cells(
            target_box(t),
            [&](Eigen::AlignedBox2d b) {
              b.min().array() -= 1e-9;
              b.max().array() += 1e-9;
              return segment_touches_box(t.a, t.b, b);
            },
            add);
      } else {
        for_cells(
            target_box(t), [](const Eigen::AlignedBox2d&) { return true; }, add);
      }
    }
    std::sort(entries.begin(), entries.end());
    start.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
    items.reserve(entries.size());
    for (auto [c, k] : entries) {
      ++start[c + 1];
      items.push_back(k);
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    words_per_row = (nx + 63) / 64;
    occupied.assign(static_cast<std::size_t>(words_per_row) * ny, 0);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (const int c = j * nx + i; start[c] != start[c + 1])
          occupied[static_cast<std::size_t>(j) * words_per_row + i / 64] |= std::uint64_t{1} << (i % 64);
  }

  void build_views() {
    view_of.assign(targets.size(), -1);
    std::vector<int> near;
    for (int k = 0; k < static_cast<int>(targets.size()); ++k) {
      const Target& point = targets[k];
      if (point.type != TargetType::Corner && point.type != TargetType::Edge) continue;
      PointView view;
      std::array<double, kSectors> clear, blocked;
      clear.fill(kViewRadius);
      blocked.fill(std::numeric_limits<double>::infinity());
      // Lowers clear over the sectors from direction `from` counter-clockwise to `to`, widened
      // by a micro-unit of pseudo-angle (a microradian or so) against rounding and against
      // walls passing within a hair of the point.
      const auto span = [](int first, int last) { return (last - first + kSectors) % kSectors + 1; };
      const auto lower = [&](const Eigen::Vector2d& from, const Eigen::Vector2d& to, double d) {
        const int first = sector_at(pseudo_angle(from) - 1e-6), last = sector_at(pseudo_angle(to) + 1e-6);
        for (int i = 0, n = span(first, last); i < n; ++i) {
          double& c = clear[(first + i) % kSectors];
          c = std::min(c, d);
        }
      };
      Eigen::AlignedBox2d box(point.a);
      box.min().array() -= kViewRadius;
      box.max().array() += kViewRadius;
      near.clear();
      for_cells(
          box, [](const Eigen::AlignedBox2d&) { return true; },
          [&](int c) { near.insert(near.end(), items.begin() + start[c], items.begin() + start[c + 1]); });
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
      for (int o : near) {
        const Target& t = targets[o];
        if (o == k || !t.occludes()) continue;
        const Eigen::Vector2d a = t.a - point.a;
        if (t.type == TargetType::Cylinder) {
          const double d = a.norm();
          if (d <= t.radius * (1 + 1e-9) + 1e-9) {
            clear.fill(0.0);  // the point inside a pillar: the exact test for every path
            continue;
          }
          if (d - t.radius >= kViewRadius) continue;
          const double half = std::asin(std::min(1.0, t.radius / d)) + 1e-9;
          lower(Eigen::Rotation2Dd(-half) * a, Eigen::Rotation2Dd(half) * a, d - t.radius);
          continue;
        }
        const Eigen::Vector2d b = t.b - point.a;
        const double d = point_segment_distance(Eigen::Vector2d::Zero(), a, b);
        if (d >= kViewRadius) continue;
        const double na = a.norm(), nb = b.norm(), turn = cross(a, b);
        if (na <= 1e-9 || nb <= 1e-9) {  // a wall from the point: it blocks its own direction only
          const Eigen::Vector2d& away = na <= 1e-9 ? b : a;
          if (away.norm() > 1e-9) lower(away, away, 0.0);
          continue;
        }
        if (std::abs(turn) <= 1e-12 * na * nb) {  // in line with the point: its two directions
          lower(a, a, d);
          lower(b, b, d);
          continue;
        }
        const bool ccw = turn > 0.0;
        lower(ccw ? a : b, ccw ? b : a, d);
        const int first = sector_of(ccw ? a : b), last = sector_of(ccw ? b : a);
        // The sectors both of whose edges cross the wall well inside its ends, if it is clear
        // of the last centimetre the exact test leaves out: the wall spans the sector, and a
        // path through it longer than the farther crossing crosses the wall (the crossing
        // distance is convex in the angle, so its largest value is at an edge).
        if (d < 0.02) continue;
        for (int i = 0, n = span(first, last); i < n; ++i) {
          const int s = (first + i) % kSectors;
          const double h0 = ray_hit(direction_at(4.0 * s / kSectors), a, b);
          const double h1 = ray_hit(direction_at(4.0 * (s + 1) / kSectors), a, b);
          const double h = std::max(h0, h1);
          if (std::isfinite(h)) blocked[s] = std::min(blocked[s], h * (1 + 1e-9) + 1e-9);
        }
      }
      for (int j = 0; j < kSectors; ++j) {
        view.clear[j] = rounded_down(clear[j] * (1 - 1e-9) - 1e-9);
        view.blocked[j] = rounded_up(blocked[j]);
      }
      view_of[k] = static_cast<int>(views.size());
      views.push_back(view);
    }
  }

  // Derives the free wedge of a point target from the planes meeting at it (geometry/junction.h).
  void derive_wedge(Target& t) const {
    std::vector<int> near;
    Eigen::AlignedBox2d box(t.a);
    box.min().array() -= kJunctionTolerance;
    box.max().array() += kJunctionTolerance;
    for_cells(
        box, [](const Eigen::AlignedBox2d&) { return true; },
        [&](int c) { near.insert(near.end(), items.begin() + start[c], items.begin() + start[c + 1]); });
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    std::vector<Target> walls;
    for (int k : near) walls.push_back(targets[k]);
    const bool concave = t.type == TargetType::Corner;
    for (const JunctionSector& s : junction_sectors(t.a, walls))
      if (s.free && (concave ? s.span < std::numbers::pi - 1e-6 : s.span > std::numbers::pi + 1e-6))
        t.wedge.push_back(s.sector);
    // No sector of the right kind (a point the map labels against its walls): seen from all
    // around rather than never.
  }
};

Scene::Scene(std::vector<Target> targets, Ground ground) {
  auto index = std::make_shared<Index>();
  index->targets = std::move(targets);
  index->ground = std::move(ground);
  index->build();
  for (Target& t : index->targets)
    if (t.is_point() && t.wedge.empty()) index->derive_wedge(t);
  index->build_views();
  index_ = std::move(index);
}

const std::vector<Target>& Scene::targets() const { return index_->targets; }

Eigen::AlignedBox2d Scene::bounds() const { return index_->bounds; }

const Ground& Scene::ground() const { return index_->ground; }

Prediction Scene::predict(const Pose2& sensor, int target, const SonarModel& model) const {
  const Eigen::Vector2d s = sensor.translation();
  Prediction p = target_geometry(s, index_->targets[target]);
  if (!p.visible()) return p;
  if (!in_cone(sensor.theta, p.theta_t, model.beta))
    p.visibility = Visibility::OutOfCone;
  else if (p.range < model.min_range || p.range > model.max_range)
    p.visibility = Visibility::OutOfRange;
  else if (occluded(s, p.point, target))
    p.visibility = Visibility::Occluded;
  return p;
}

bool Scene::occluded(const Eigen::Vector2d& from, const Eigen::Vector2d& to, int ignore) const {
  const Index& ix = *index_;
  // A point target's own echo: its view decides most paths without a walk.
  if (ignore >= 0 && ix.view_of[ignore] >= 0 && to == ix.targets[ignore].a && from != to) {
    const Index::PointView& view = ix.views[ix.view_of[ignore]];
    const Eigen::Vector2d v = from - to;
    const int k = sector_of(v);
    const double r2 = v.squaredNorm(), clear = view.clear[k], blocked = view.blocked[k];
    if (r2 < clear * clear) return false;
    if (r2 > blocked * blocked) return true;
  }
  const Eigen::Vector2d d = to - from;
  const double len = d.norm();
  if (len <= kEchoClearance) return false;
  const Eigen::Vector2d end = to - (kEchoClearance / len) * d;
  bool hit = false;
  int tested[64];
  int ntested = 0;
  ix.for_cells_along(from, end, [&](int c) {
    for (int i = ix.start[c]; i < ix.start[c + 1] && !hit; ++i) {
      const int k = ix.items[i];
      const Target& t = ix.targets[k];
      if (k == ignore || !t.occludes()) continue;
      if (std::find(tested, tested + ntested, k) != tested + ntested) continue;
      if (ntested < 64) tested[ntested++] = k;
      hit = t.type == TargetType::Plane ? detail::segments_intersect(from, end, t.a, t.b)
                                        : detail::segment_within(from, end, t.a, t.radius);
    }
    return hit;
  });
  return hit;
}

void Scene::query(const Eigen::AlignedBox2d& box, std::vector<int>& out) const {
  query_cells(
      box, [](const Eigen::AlignedBox2d&) { return true; }, out);
}

void Scene::query(const Eigen::AlignedBox2d& box, const Eigen::Vector2d& centre, double r0, double r1,
                  std::vector<int>& out) const {
  // A cell reaches the ring if its nearest point is within r1 and its farthest beyond r0 (with
  // a nanometre of slack: a target on a cell's edge may be filed in either neighbour).
  const double near2 = (r1 + 1e-9) * (r1 + 1e-9), far2 = std::max(0.0, r0 - 1e-9) * std::max(0.0, r0 - 1e-9);
  query_cells(
      box,
      [&](const Eigen::AlignedBox2d& cell) {
        const Eigen::Vector2d nearest = centre.cwiseMax(cell.min()).cwiseMin(cell.max());
        const Eigen::Vector2d farthest = (centre - cell.min()).cwiseAbs().cwiseMax((centre - cell.max()).cwiseAbs());
        return (nearest - centre).squaredNorm() <= near2 && farthest.squaredNorm() >= far2;
      },
      out);
}

template <class Keep>
void Scene::query_cells(const Eigen::AlignedBox2d& box, Keep keep, std::vector<int>& out) const {
  const Index& ix = *index_;
  const std::size_t first = out.size();
  ix.for_full_cells(box, keep, [&](int c) {
    out.insert(out.end(), ix.items.begin() + ix.start[c], ix.items.begin() + ix.start[c + 1]);
  });
  std::sort(out.begin() + first, out.end());
  out.erase(std::unique(out.begin() + first, out.end()), out.end());
}

}  // namespace echoloc
