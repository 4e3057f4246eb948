#include "relocation/align_features.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace echoloc::alignment {

std::vector<Item> items_of(const FeatureMap& map) {
  std::vector<Item> items;
  items.reserve(map.features.size());
  for (const Feature& f : map.features) {
    Item it;
    it.type = f.target.type;
    it.a = f.target.a;
    it.radius = f.target.radius;
    if (it.plane()) {
      it.b = f.target.b;
      it.length = (it.b - it.a).norm();
      if (it.length > 0.0) it.dir = (it.b - it.a) / it.length;
    } else {
      it.b = it.a;
    }
    items.push_back(it);
  }
  return items;
}

Rigid Rigid::of(const Pose2& pose) { return {std::cos(pose.theta), std::sin(pose.theta), pose.translation()}; }

Pose2 Rigid::pose() const { return {t.x(), t.y(), std::atan2(s, c)}; }

Item transformed(const Item& item, const Rigid& transform) {
  Item out = item;
  out.a = transform.apply(item.a);
  if (item.plane()) {
    out.b = transform.apply(item.b);
    out.dir = transform.rotate(item.dir);
  } else {
    out.b = out.a;
  }
  return out;
}

Item transformed(const Item& item, const Pose2& pose) { return transformed(item, Rigid::of(pose)); }

Tolerances::Tolerances(const AlignConfig& config)
    : position(config.position_tolerance),
      radius(config.radius_tolerance),
      sin_angle(std::sin(config.angle_tolerance)),
      corner_matches_edge(config.corner_matches_edge) {}

double distance(const Eigen::Vector2d& p, const Item& s) {
  if (!s.plane()) return (p - s.a).norm();
  const double t = std::clamp((p - s.a).dot(s.dir), 0.0, s.length);
  return (p - (s.a + t * s.dir)).norm();
}

namespace {

bool segments_cross(const Item& u, const Item& v) {
  const double d1 = cross(u.dir, v.a - u.a), d2 = cross(u.dir, v.b - u.a);
  const double d3 = cross(v.dir, u.a - v.a), d4 = cross(v.dir, u.b - v.a);
  return d1 * d2 < 0.0 && d3 * d4 < 0.0;
}

}  // namespace

double distance(const Item& u, const Item& v) {
  if (!u.plane()) return distance(u.a, v);
  if (!v.plane()) return distance(v.a, u);
  if (segments_cross(u, v)) return 0.0;
  return std::min({distance(u.a, v), distance(u.b, v), distance(v.a, u), distance(v.b, u)});
}

double plane_match_score(const Item& l, const Item& g, double tol, double sin_angle) {
  // Directions agree modulo pi: |sin| of the angle between the lines.
  if (std::abs(cross(l.dir, g.dir)) > sin_angle) return -1.0;
  const double perpendicular = std::abs(cross(g.dir, l.centre() - g.a));
  if (perpendicular > tol) return -1.0;
  // Overlap along the global line, the global segment widened by the tolerance.
  const double s0 = (l.a - g.a).dot(g.dir), s1 = (l.b - g.a).dot(g.dir);
  if (std::max(s0, s1) < -tol || std::min(s0, s1) > g.length + tol) return -1.0;
  return perpendicular;
}

double match_residual(const Item& l, const Item& g) {
  if (!l.plane()) return (l.a - g.a).norm();
  const double da = cross(g.dir, l.a - g.a), db = cross(g.dir, l.b - g.a);
  return std::sqrt(0.5 * (da * da + db * db));
}

// ---------------------------------------------------------------------------- GlobalIndex

double excess(const Item& s, const Eigen::Vector2d& x) {
  const double u = (x - s.a).dot(s.dir);
  return std::max({0.0, -u, u - s.length});
}

Eigen::Vector2d line_intersection(const Item& u, const Item& v) {
  return u.a + cross(v.a - u.a, v.dir) / cross(u.dir, v.dir) * u.dir;
}

PairKey pair_key(const Item& p, const Item& q) {
  if (!p.plane() && !q.plane()) return {(p.a - q.a).norm(), 0.0};
  if (p.plane() && q.plane()) {
    const Eigen::Vector2d x = line_intersection(p, q);
    return {excess(p, x), excess(q, x)};
  }
  const Item& point = p.plane() ? q : p;
  const Item& plane = p.plane() ? p : q;
  return {std::abs(cross(plane.dir, point.a - plane.a)), excess(plane, point.a)};
}

GlobalIndex::GlobalIndex(std::vector<Item> items, double pair_radius, double min_crossing_angle, double near,
                         double min_cell)
    : items_(std::move(items)) {
  build_grid(near, min_cell);
  build_pairs(pair_radius, min_crossing_angle);
  build_point_mask(near);
}

void GlobalIndex::build_point_mask(double near) {
  Eigen::AlignedBox2d bounds;
  for (const Item& it : items_)
    if (!it.plane()) bounds.extend(it.a);
  if (bounds.isEmpty()) return;      // no points: no bit is ever set
  const double reach = near + 1e-6;  // a micrometre against rounding in the cell of a query
  bounds.min().array() -= reach;
  bounds.max().array() += reach;
  const Eigen::Vector2d size = bounds.sizes();
  // Cells a third of `near` wide, coarser if that would take more than 2^26 bits (8 MB).
  constexpr double kMaxBits = double(1 << 26);
  const double cell =
      std::max({near / 3.0, std::sqrt(size.x() * size.y() / kMaxBits), size.x() / 16384.0, size.y() / 16384.0});
  mask_origin_ = bounds.min();
  mask_nx_ = int(size.x() / cell) + 1;
  const int ny = int(size.y() / cell) + 1;
  mask_per_metre_ = 1.0 / cell;  // a query's cell may differ by rounding: the micrometre
  mask_size_ = {double(mask_nx_), double(ny)};
  mask_.assign((std::size_t(mask_nx_) * std::size_t(ny) + 63) / 64, 0);
  for (const Item& it : items_) {
    if (it.plane()) continue;
    const Eigen::Array2d lo = (it.a.array() - reach - mask_origin_.array()) / cell;
    const Eigen::Array2d hi = (it.a.array() + reach - mask_origin_.array()) / cell;
    for (int iy = std::max(0, int(lo.y())); iy <= std::min(ny - 1, int(hi.y())); ++iy) {
      for (int ix = std::max(0, int(lo.x())); ix <= std::min(mask_nx_ - 1, int(hi.x())); ++ix) {
        // The cell, if its box comes within reach of the point.
        const Eigen::Vector2d cell_lo = mask_origin_ + cell * Eigen::Vector2d(ix, iy);
        const Eigen::Vector2d gap = (cell_lo - it.a).cwiseMax(it.a - (cell_lo.array() + cell).matrix()).cwiseMax(0.0);
        if (gap.squaredNorm() > reach * reach) continue;
        const std::size_t k = std::size_t(iy) * std::size_t(mask_nx_) + std::size_t(ix);
        mask_[k >> 6] |= std::uint64_t(1) << (k & 63);
      }
    }
  }
}

void GlobalIndex::build_grid(double near, double min_cell) {
  Eigen::AlignedBox2d bounds;
  for (const Item& it : items_) {
    bounds.extend(it.a);
    bounds.extend(it.b);
  }
  bounds.min().array() -= near;
  bounds.max().array() += near;
  const Eigen::Vector2d size = bounds.sizes().cwiseMax(1e-9);
  // Cells of at least min_cell, and no more cells than a few per feature (sparse, huge maps).
  const double max_cells = 4.0 * double(items_.size()) + 64.0;
  cell_size_ = std::max(min_cell, std::sqrt(size.x() * size.y() / max_cells));
  cell_size_ = std::max({cell_size_, size.x() / 4096.0, size.y() / 4096.0});
  origin_ = bounds.min();
  nx_ = int(std::floor(size.x() / cell_size_)) + 1;  // the maximum lies inside the last cell
  ny_ = int(std::floor(size.y() / cell_size_)) + 1;

  // The cells each item occupies: those coming within `near` of it (for a plane, the cells
  // whose centre is within half a diagonal + near of the segment: a superset).
  struct Entry {
    int cell, plane, item;
    bool operator<(const Entry& o) const {
      return cell != o.cell ? cell < o.cell : plane != o.plane ? plane < o.plane : item < o.item;
    }
  };
  std::vector<Entry> entries;
  for (int i = 0; i < int(items_.size()); ++i) {
    const Item& it = items_[i];
    Eigen::Array2i lo, hi;
    Eigen::AlignedBox2d box(it.a.cwiseMin(it.b), it.a.cwiseMax(it.b));
    box.min().array() -= near;
    box.max().array() += near;
    cell_range(box, lo, hi);
    for (int iy = lo.y(); iy <= hi.y(); ++iy) {
      for (int ix = lo.x(); ix <= hi.x(); ++ix) {
        const Eigen::Vector2d centre = origin_ + cell_size_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
        if (it.plane() && distance(centre, it) > 0.7072 * cell_size_ + near) continue;
        entries.push_back({iy * nx_ + ix, it.plane() ? 1 : 0, i});
      }
    }
  }
  std::sort(entries.begin(), entries.end());
  const std::size_t cells = std::size_t(nx_) * ny_;
  cell_start_.assign(cells + 1, 0);
  for (const Entry& e : entries) ++cell_start_[e.cell + 1];
  for (std::size_t k = 1; k < cell_start_.size(); ++k) cell_start_[k] += cell_start_[k - 1];
  cell_planes_.assign(cell_start_.begin() + 1, cell_start_.end());  // no planes: the cell's end
  cell_items_.resize(entries.size());
  for (std::size_t k = entries.size(); k-- > 0;) {
    cell_items_[k] = entries[k].item;
    if (entries[k].plane) cell_planes_[entries[k].cell] = int(k);
  }
}

bool GlobalIndex::cell_range(const Eigen::AlignedBox2d& box, Eigen::Array2i& lo, Eigen::Array2i& hi) const {
  const Eigen::Array2d l = (box.min() - origin_).array() / cell_size_;
  const Eigen::Array2d h = (box.max() - origin_).array() / cell_size_;
  if (h.x() < 0.0 || h.y() < 0.0 || l.x() >= nx_ || l.y() >= ny_) {
    lo = {0, 0};
    hi = {-1, -1};
    return false;
  }
  // Truncation is the floor here: negatives (and NaN) clamp to 0, beyond the grid to its end.
  lo = {!(l.x() >= 0.0) ? 0 : int(l.x()), !(l.y() >= 0.0) ? 0 : int(l.y())};
  hi = {!(h.x() < nx_) ? nx_ - 1 : int(h.x()), !(h.y() < ny_) ? ny_ - 1 : int(h.y())};
  return true;
}

void GlobalIndex::build_pairs(double radius, double min_crossing_angle) {
  const double sin_crossing = std::sin(min_crossing_angle);
  std::vector<int> seen(items_.size(), -1);
  for (int p = 0; p < int(items_.size()); ++p) {
    const Item& it = items_[p];
    Eigen::AlignedBox2d box(it.a.cwiseMin(it.b), it.a.cwiseMax(it.b));
    box.min().array() -= radius;
    box.max().array() += radius;
    Eigen::Array2i lo, hi;
    cell_range(box, lo, hi);
    for (int iy = lo.y(); iy <= hi.y(); ++iy) {
      for (int ix = lo.x(); ix <= hi.x(); ++ix) {
        for (int q : cell(ix, iy)) {
          if (q == p || seen[q] == p) continue;
          seen[q] = p;
          const Item& other = items_[q];
          if (distance(it, other) > radius) continue;
          if (it.plane() && other.plane() && std::abs(cross(it.dir, other.dir)) < sin_crossing) {
            continue;
          }
          const PairKey k = pair_key(it, other);
          tables_[4 * int(it.type) + int(other.type)].push_back({float(k.key), float(k.extra), p, q});
        }
      }
    }
  }
  for (auto& table : tables_) {
    std::sort(table.begin(), table.end(), [](const GlobalPair& u, const GlobalPair& v) {
      return u.key < v.key || (u.key == v.key && (u.p < v.p || (u.p == v.p && u.q < v.q)));
    });
  }
}

// -------------------------------------------------------------------------------- Matcher

Matcher::Matcher(const GlobalIndex& global, const std::vector<Item>& local, const Tolerances& tolerances)
    : global_(global),
      local_(local),
      tolerances_(tolerances),
      seen_(global.items().size(), 0u),
      used_global_(global.items().size(), 0u),
      used_local_(local.size(), 0u) {
  Eigen::AlignedBox2d box;
  for (const Item& it : local) {
    box.extend(it.a);
    box.extend(it.b);
  }
  const auto far = [&](int l) { return (local[l].centre() - box.center()).squaredNorm(); };
  for (int l = 0; l < int(local.size()); ++l) order_.push_back(l);
  std::stable_sort(order_.begin(), order_.end(), [&](int u, int v) {
    if (local[u].plane() != local[v].plane()) return !local[u].plane();
    return far(u) > far(v);
  });
}

unsigned Matcher::next_stamp() {
  if (++stamp_ == 0) {  // wrapped: forget every old stamp
    std::fill(seen_.begin(), seen_.end(), 0u);
    std::fill(used_global_.begin(), used_global_.end(), 0u);
    std::fill(used_local_.begin(), used_local_.end(), 0u);
    stamp_ = 1;
  }
  return stamp_;
}

void Matcher::point_candidates(int local, const Item& item, const Eigen::Vector2d& p) {
  // One cell holds every global item within tolerance (type and radius do not move).
  const auto& globals = global_.items();
  const double tol2 = tolerances_.position * tolerances_.position;
  for (int g : global_.near_points(p)) {
    const Item& global = globals[g];
    if (!compatible(item, global, tolerances_)) continue;
    const double d2 = (p - global.a).squaredNorm();
    if (d2 <= tol2) candidates_.push_back({std::sqrt(d2), local, g});
  }
}

void Matcher::plane_candidates(int local, const Item& moved) {
  // A matching global plane comes near the local segment: within tolerance, plus what the
  // angle tolerance allows at the segment's ends, plus the overlap slack. The cells of the
  // segment's box widened by that (a superset).
  const auto& globals = global_.items();
  const double margin = tolerances_.position + 0.5 * moved.length * tolerances_.sin_angle;
  Eigen::AlignedBox2d box(moved.a.cwiseMin(moved.b), moved.a.cwiseMax(moved.b));
  box.min().array() -= margin;
  box.max().array() += margin;
  Eigen::Array2i lo, hi;
  global_.cell_range(box, lo, hi);
  const unsigned stamp = next_stamp();
  for (int iy = lo.y(); iy <= hi.y(); ++iy) {
    for (int ix = lo.x(); ix <= hi.x(); ++ix) {
      for (int g : global_.cell_planes(ix, iy)) {
        if (seen_[g] == stamp) continue;
        seen_[g] = stamp;
        const double score = match_score(moved, globals[g], tolerances_);
        if (score >= 0.0) candidates_.push_back({score, local, g});
      }
    }
  }
}

std::vector<Match> Matcher::match(const Rigid& pose, int needed, std::array<int, 2> known) {
  candidates_.clear();
  const int n = int(local_.size());
  int misses = 0;
  const auto gather = [&](int l) {  // false: a miss
    const std::size_t before = candidates_.size();
    const Item& item = local_[l];
    if (item.plane()) {
      plane_candidates(l, transformed(item, pose));
    } else if (const Eigen::Vector2d p = pose.apply(item.a); global_.point_near(p)) {
      point_candidates(l, item, p);  // (most points at a wrong pose end at the bitmap)
    }
    return candidates_.size() > before;
  };
  for (int l : order_)
    if (l != known[0] && l != known[1] && !gather(l) && n - ++misses < needed) return {};
  for (int l : known)
    if (l >= 0 && !gather(l) && n - ++misses < needed) return {};
  // One-to-one, nearest first (the order gathered does not matter).
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& u, const Candidate& v) {
    if (u.score != v.score) return u.score < v.score;
    return u.local != v.local ? u.local < v.local : u.global < v.global;
  });
  const unsigned stamp = next_stamp();
  std::vector<Match> assignment;
  for (const Candidate& c : candidates_) {
    if (used_local_[c.local] == stamp || used_global_[c.global] == stamp) continue;
    used_local_[c.local] = used_global_[c.global] = stamp;
    assignment.push_back({c.local, c.global, c.score});
  }
  if (int(assignment.size()) < needed) return {};
  std::sort(assignment.begin(), assignment.end(),
            [](const Match& u, const Match& v) { return u.observation < v.observation; });
  return assignment;
}

}  // namespace echoloc::alignment
