#include "local_mapping/local_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <queue>
#include <unordered_map>
#include <utility>

#include "local_mapping/fusion.h"

namespace echoloc {
namespace {
using namespace fusion;

// A hypothesised target: a line, or a point (radius 0) or circle.
struct Hypothesis {
  bool plane = true;
  Line line;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double rms = 0.0;
  std::array<int, 2> pair = {-1, -1};  // the two rays that proposed it
};

// cos_half: of the plane cone; cos_point_half: of the point cone.
bool agrees(const Hypothesis& h, const Ray& r, double cos_half, double cos_point_half) {
  return h.plane ? fusion::agrees(h.line, r, cos_half) : fusion::agrees(h.p, r, cos_point_half, h.radius);
}

// Uniform grid over sensor positions, for the rays near a place.
class RayGrid {
 public:
  RayGrid(const std::vector<Ray>& rays, double cell) : cell_(cell) {
    for (int k = 0; k < int(rays.size()); ++k) cells_[key(rays[k].s)].push_back(k);
  }
  // The cell holding s: every place in one cell has the same near rays.
  long long key(const Eigen::Vector2d& s) const {
    const auto [ix, iy] = cell_of(s);
    return pack(ix, iy);
  }
  // The rays of the 3 x 3 cells around s's, cell by cell, each cell's in ray order.
  template <typename F>
  void near_cells(const Eigen::Vector2d& s, F&& visit_cell) const {
    const auto [ix, iy] = cell_of(s);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(pack(ix + dx, iy + dy));
        if (it != cells_.end()) visit_cell(it->second);
      }
  }

 private:
  std::pair<long long, long long> cell_of(const Eigen::Vector2d& s) const {
    return {std::llround(std::floor(s.x() / cell_)), std::llround(std::floor(s.y() / cell_))};
  }
  static long long pack(long long ix, long long iy) { return (ix << 32) ^ (iy & 0xffffffffLL); }
  double cell_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

class Builder {
 public:
  Builder(std::span<const Observation> observations, const LocalMapConfig& config)
      : config_(config),
        cos_half_(std::cos(0.5 * config.beta)),
        cos_point_half_(std::cos(0.5 * config.point_cone())),
        widest_(std::max(config.beta, config.point_cone())),
        cos_beta_(std::cos(widest_)),
        near_reach_(2.0 * std::numbers::sqrt2 * config.max_pair_baseline * (1.0 + 1e-9)) {
    for (int k = 0; k < int(observations.size()); ++k) {
      const Observation& o = observations[k];
      if (!(o.range > 0.0) || !(o.range <= config.max_range) || !o.sensor.finite()) continue;
      Ray r;
      r.s = o.sensor.translation();
      r.u = {std::cos(o.sensor.theta), std::sin(o.sensor.theta)};
      r.range = o.range;
      r.tolerance = config.range_tolerance + config.range_tolerance_per_metre * o.range +
                    config.drift_per_metre * std::max(0.0, o.travelled);
      rays_.push_back(r);
      index_.push_back(k);
      sector_.push_back(BySector::sector_of(std::atan2(r.u.y(), r.u.x())));
    }
    assigned_.assign(rays_.size(), 0);
    std::vector<int> all(rays_.size());
    for (int k = 0; k < int(rays_.size()); ++k) all[k] = k;
    all_by_sector_.assign(all, sector_);
  }

  LocalMap run() {
    const RayGrid grid(rays_, config_.max_pair_baseline);
    hypothesise(grid);
    select(grid);
    for (int k = 0; k < int(rays_.size()); ++k)
      if (!assigned_[k]) map_.unexplained.push_back(index_[k]);
    return std::move(map_);
  }

 private:
  // Rays sorted by the sector (of 16) their axis points into. A ray agrees with a wall only
  // if its axis lies within beta/2 of the wall's normal (Eq. 3.2), so a wall's votes and
  // support are looked for in the few sectors around its normal: a quarter of the rays of a
  // 24-sonar ring.
  struct BySector {
    static constexpr int kSectors = 16;
    std::vector<int> rays;
    std::array<int, kSectors + 1> start{};

    // `all` (ray indices), each sector in the order given.
    void assign(const std::vector<int>& all, const std::vector<int>& sector_of_ray) {
      start.fill(0);
      for (int k : all) ++start[sector_of_ray[k] + 1];
      for (int k = 0; k < kSectors; ++k) start[k + 1] += start[k];
      std::array<int, kSectors> next;
      std::copy(start.begin(), start.end() - 1, next.begin());
      rays.resize(all.size());
      for (int k : all) rays[next[sector_of_ray[k]]++] = k;
    }
    static int sector_of(double angle) {  // angle in [-pi, pi]
      const int k = static_cast<int>(std::floor((angle + std::numbers::pi) / (2.0 * std::numbers::pi) * kSectors));
      return std::clamp(k, 0, kSectors - 1);
    }
    // Visits the rays of the sectors meeting the axes within beta/2 of `normal` (and a
    // microradian, for rounding), wrapping round.
    template <class Visit>
    void near_axis(const Eigen::Vector2d& normal, double beta, Visit visit) const {
      const double angle = std::atan2(normal.y(), normal.x()), half = 0.5 * beta + 1e-6;
      const double width = 2.0 * std::numbers::pi / kSectors;
      const int first = static_cast<int>(std::floor((angle - half + std::numbers::pi) / width));
      const int last = static_cast<int>(std::floor((angle + half + std::numbers::pi) / width));
      for (int j = first; j <= std::min(last, first + kSectors - 1); ++j) {
        const int sector = ((j % kSectors) + kSectors) % kSectors;
        for (int q = start[sector]; q < start[sector + 1]; ++q) visit(rays[q]);
      }
    }
  };

  // Hypotheses from pairs of nearby rays, each voted for by the rays near the pair.
  void hypothesise(const RayGrid& grid) {
    std::vector<int> near;
    std::vector<std::size_t> ends;  // where each cell's run of `near` ends (each run ascending)
    BySector near_by_sector;
    std::optional<long long> near_cell;  // the cell `near` was gathered for: a frame's rays share one
    for (int i = 0; i < int(rays_.size()); ++i) {
      if (const long long cell = grid.key(rays_[i].s); cell != near_cell) {
        near_cell = cell;
        near.clear();
        ends.clear();
        grid.near_cells(rays_[i].s, [&](const std::vector<int>& rays) {
          near.insert(near.end(), rays.begin(), rays.end());
          ends.push_back(near.size());
        });
        near_by_sector.assign(near, sector_);
      }
      // The pairs (i, j > i), in `near` order: each run from its first ray after i.
      for (std::size_t run = 0, begin = 0; run < ends.size(); begin = ends[run++]) {
        const auto end = near.begin() + static_cast<std::ptrdiff_t>(ends[run]);
        for (auto j = std::upper_bound(near.begin() + static_cast<std::ptrdiff_t>(begin), end, i); j != end; ++j)
          hypothesise(i, *j, near, near_by_sector);
      }
    }
  }

  // The lines and points the rays i and j may both have heard, each voted for by the rays near.
  void hypothesise(int i, int j, const std::vector<int>& near, const BySector& near_by_sector) {
    const Ray& a = rays_[i];
    const Ray& b = rays_[j];
    const double baseline = (a.s - b.s).norm();
    if (baseline < config_.min_pair_baseline || baseline > config_.max_pair_baseline) return;
    if (std::abs(a.range - b.range) > baseline + a.tolerance + b.tolerance) return;
    // Both cones must hold the target: their axes differ by at most beta, plus the angle the
    // baseline subtends at the target (points).
    const double spread = widest_ + baseline / std::min(a.range, b.range);
    // (cos(spread) <= cos(beta): only axes further apart than beta need it.)
    if (const double dot = a.u.dot(b.u); dot < cos_beta_ && spread < std::numbers::pi && dot < std::cos(spread)) return;
    Line lines[2];
    for (int t = 0, n = common_tangents(a, b, lines); t < n; ++t) {
      Hypothesis h;
      h.pair = {i, j};
      h.line = lines[t];
      if (line_in_cone(h.line, a, cos_half_) && line_in_cone(h.line, b, cos_half_)) vote(h, near, near_by_sector);
    }
    Eigen::Vector2d points[2];
    for (int t = 0, n = common_points(a, b, points); t < n; ++t) {
      Hypothesis h;
      h.pair = {i, j};
      h.plane = false;
      h.p = points[t];
      if (point_in_cone(h.p, a, cos_point_half_) && point_in_cone(h.p, b, cos_point_half_))
        vote(h, near, near_by_sector);
    }
  }

  // The rays near the pair agreeing with h (this loop is most of the local map's time).
  void vote(const Hypothesis& h, const std::vector<int>& near, const BySector& near_by_sector) {
    int votes = 0;
    const auto point_votes = [&](int k) { votes += fusion::agrees(h.p, rays_[k], cos_point_half_, h.radius); };
    if (h.plane) {
      near_by_sector.near_axis(h.line.n, config_.beta,
                               [&](int k) { votes += fusion::agrees(h.line, rays_[k], cos_half_); });
    } else if (const Eigen::Vector2d to = h.p - rays_[h.pair[0]].s; to.norm() > near_reach_) {
      // The near rays' sensors lie within near_reach_ of the pair's first, so the direction
      // from any of them to the point is within asin(near_reach_ / |to|) of `to`: only axes
      // within beta/2 of that can hold the point in their cone.
      near_by_sector.near_axis(to, config_.point_cone() + 2.0 * std::asin(near_reach_ / to.norm()), point_votes);
    } else {
      for (int k : near) point_votes(k);
    }
    if (votes < config_.min_support) return;
    queue_.push({votes, int(hypotheses_.size())});
    hypotheses_.push_back(h);
  }

  // The unassigned rays agreeing with h (all of them, not only those near its pair).
  std::vector<int> support_of(const Hypothesis& h) const {
    std::vector<int> out;
    if (h.plane) {  // in ray order, as the fits expect
      all_by_sector_.near_axis(h.line.n, config_.beta, [&](int k) {
        if (!assigned_[k] && fusion::agrees(h.line, rays_[k], cos_half_)) out.push_back(k);
      });
      std::sort(out.begin(), out.end());
      return out;
    }
    for (int k = 0; k < int(rays_.size()); ++k)
      if (!assigned_[k] && agrees(h, rays_[k], cos_half_, cos_point_half_)) out.push_back(k);
    return out;
  }

  std::vector<Ray> rays_of(const std::vector<int>& support) const {
    std::vector<Ray> out;
    for (int k : support) out.push_back(rays_[k]);
    return out;
  }

  // Fit the model to its support and gather the support again, twice.
  std::vector<int> refit(Hypothesis& h, std::vector<int> support) const {
    for (int round = 0; round < 2 && int(support.size()) >= 3; ++round) {
      const std::vector<Ray> rays = rays_of(support);
      if (h.plane) {
        const LineFit f = fit_line(rays, h.line);
        h.line = f.line;
        h.rms = f.rms;
      } else {
        const PointFit f = fit_point(rays, h.p, h.radius > 0.0, h.radius);
        h.p = f.p;
        h.radius = f.radius;
        h.rms = f.rms;
      }
      support = support_of(h);
    }
    return support;
  }

  // The same rays explained by the other model (plane <-> point).
  Hypothesis alternative(const Hypothesis& h, const std::vector<int>& support) const {
    Hypothesis alt;
    alt.plane = !h.plane;
    if (alt.plane) {  // normal: mean direction from the sensors to the point
      Eigen::Vector2d n = Eigen::Vector2d::Zero();
      for (int k : support) n += (h.p - rays_[k].s).normalized();
      alt.line.n = n.normalized();
      double c = 0.0;
      for (int k : support) c += alt.line.n.dot(rays_[k].s) + rays_[k].range;
      alt.line.c = c / double(support.size());
    } else {  // the mean specular point
      Eigen::Vector2d p = Eigen::Vector2d::Zero();
      for (int k : support) p += foot(h.line, rays_[k].s);
      alt.p = p / double(support.size());
    }
    return alt;
  }

  // The widest spread of the views' positions, and of their directions seen from a point.
  double view_baseline(const std::vector<int>& support) const {
    double widest = 0.0;
    for (std::size_t i = 0; i < support.size(); ++i)
      for (std::size_t j = i + 1; j < support.size(); ++j)
        widest = std::max(widest, (rays_[support[i]].s - rays_[support[j]].s).norm());
    return widest;
  }
  double view_angle(const Eigen::Vector2d& p, const std::vector<int>& support) const {
    double lo = 1e9, hi = -1e9;
    const Eigen::Vector2d ref = (rays_[support.front()].s - p).normalized();
    for (int k : support) {
      const Eigen::Vector2d d = (rays_[k].s - p).normalized();
      const double a = std::atan2(ref.x() * d.y() - ref.y() * d.x(), ref.dot(d));
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
    return hi - lo;
  }

  // The rms of the residuals in units of each return's tolerance.
  double normalized_rms(const Hypothesis& h, const std::vector<int>& support) const {
    double sum = 0.0;
    for (int k : support) {
      const Ray& r = rays_[k];
      const double e = h.plane ? line_residual(h.line, r) : point_residual(h.p, r, h.radius);
      sum += (e / r.tolerance) * (e / r.tolerance);
    }
    return std::sqrt(sum / double(support.size()));
  }

  // The better-supported of the hypothesis and its alternative model (ties: smaller rms).
  std::vector<int> classify(Hypothesis& h) const {
    std::vector<int> support = refit(h, support_of(h));
    if (int(support.size()) < 3) return support;
    Hypothesis alt = alternative(h, support);
    std::vector<int> alt_support = refit(alt, support_of(alt));
    if (alt_support.size() > support.size() || (alt_support.size() == support.size() && alt.rms < h.rms)) {
      h = alt;
      support = std::move(alt_support);
    }
    if (!h.plane && int(support.size()) >= 3 && view_angle(h.p, support) >= config_.min_cylinder_view_angle) {
      Hypothesis circle = h;
      circle.radius = config_.min_cylinder_radius;
      std::vector<int> circle_support = refit(circle, support);
      if (circle.radius >= config_.min_cylinder_radius && circle.radius <= config_.max_cylinder_radius &&
          circle_support.size() >= support.size() && circle.rms < h.rms) {
        h = circle;
        support = std::move(circle_support);
      }
    }
    return support;
  }

  // Lazy greedy: the strongest hypothesis first; its support is recounted among the rays
  // still free, and it is accepted only while it still beats the next one's (stale) votes.
  void select(const RayGrid&) {
    while (!queue_.empty()) {
      const auto [votes, index] = queue_.top();
      queue_.pop();
      Hypothesis h = hypotheses_[index];
      // Its proposing pair already explained: a stronger feature has those returns (a
      // 40-frame window queues ~4700 hypotheses for ~25 features; refitting each cost 2/3 of
      // the local map's time).
      const std::array<int, 2> pair = h.pair;
      if (assigned_[pair[0]] || assigned_[pair[1]]) continue;
      const std::vector<int> support = classify(h);
      h.pair = pair;  // classify may have swapped in the other model, proposed by the same pair
      const int count = int(support.size());
      if (count < config_.min_support || view_baseline(support) < config_.min_view_baseline ||
          normalized_rms(h, support) > config_.max_normalized_rms)
        continue;
      if (!queue_.empty() && count < queue_.top().first) {  // weaker now: wait its turn
        queue_.push({count, int(hypotheses_.size())});
        hypotheses_.push_back(h);
        continue;
      }
      accept(h, support);
    }
  }

  void accept(const Hypothesis& h, const std::vector<int>& support) {
    if (!h.plane) return add_point(h, support);
    // One wall per run of specular points without a gap wider than max_plane_gap; runs too
    // small to be a feature leave their returns free for others.
    const Eigen::Vector2d along(-h.line.n.y(), h.line.n.x());
    std::vector<std::pair<double, int>> feet;
    for (int k : support) feet.emplace_back(along.dot(foot(h.line, rays_[k].s)), k);
    std::sort(feet.begin(), feet.end());
    std::vector<int> run;
    for (std::size_t i = 0; i < feet.size(); ++i) {
      run.push_back(feet[i].second);
      if (i + 1 == feet.size() || feet[i + 1].first - feet[i].first > config_.max_plane_gap) {
        if (int(run.size()) >= 3) add_plane(h, run);
        run.clear();
      }
    }
  }

  void add_plane(const Hypothesis& h, std::vector<int> support) {
    LocalFeature f;
    const std::vector<Ray> rays = rays_of(support);
    const LineFit fit = fit_line(rays, h.line);
    const Eigen::Vector2d along(-fit.line.n.y(), fit.line.n.x());
    double lo = 1e18, hi = -1e18;
    const Eigen::Vector2d origin = foot(fit.line, rays.front().s);
    for (const Ray& r : rays) {
      const double t = along.dot(foot(fit.line, r.s) - origin);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    const double pad = std::max(0.0, 0.5 * (kMinPlaneLength - (hi - lo)));
    // a -> b runs along `along`; the sensors are on its left (n points away from them).
    f.target = Target::plane(origin + (lo - pad) * along, origin + (hi + pad) * along, FreeSide::Left);
    f.rms = fit.rms;
    f.sigma_position = fit.sigma_offset;
    f.sigma_angle = fit.sigma_angle;
    keep(std::move(f), support);
  }

  void add_point(const Hypothesis& h, const std::vector<int>& support) {
    LocalFeature f;
    const PointFit fit = fit_point(rays_of(support), h.p, h.radius > 0.0, h.radius);
    f.target = h.radius > 0.0 ? Target::cylinder(fit.p, fit.radius) : Target::corner(fit.p);
    f.rms = fit.rms;
    const Eigen::Matrix2d& c = fit.covariance;  // its larger eigenvalue, in closed form
    const double larger = 0.5 * (c(0, 0) + c(1, 1)) + std::hypot(0.5 * (c(0, 0) - c(1, 1)), c(0, 1));
    f.sigma_position = std::sqrt(std::max(0.0, larger));
    keep(std::move(f), support);
  }

  void keep(LocalFeature f, const std::vector<int>& support) {
    for (int k : support) {
      assigned_[k] = 1;
      f.support.push_back(index_[k]);
    }
    std::sort(f.support.begin(), f.support.end());
    map_.features.push_back(std::move(f));
  }

  // A plane seen at one specular point still has this length (metres), so it is a valid
  // segment; alignment only asks a local plane to lie within a global one.
  static constexpr double kMinPlaneLength = 0.10;

  const LocalMapConfig& config_;
  const double cos_half_;        // of the plane cone
  const double cos_point_half_;  // of the point cone
  const double widest_;          // the wider of the two cones
  const double cos_beta_;        // its cosine
  // How far apart a ray's sensor and those of its near rays can be (the 3 x 3 grid cells of
  // max_pair_baseline around it), a little more for rounding.
  const double near_reach_;
  std::vector<Ray> rays_;
  std::vector<int> index_;   // ray -> observation
  std::vector<int> sector_;  // ray -> the sector its axis points into (BySector)
  BySector all_by_sector_;
  std::vector<char> assigned_;  // per ray (char, not bool: read in the support loops)
  std::vector<Hypothesis> hypotheses_;
  std::priority_queue<std::pair<int, int>> queue_;  // (votes, hypothesis); ties: later first
  LocalMap map_;
};

}  // namespace

FeatureMap LocalMap::feature_map(const std::string& name) const {
  FeatureMap map;
  map.name = name;
  for (std::size_t k = 0; k < features.size(); ++k) {
    Feature f;
    f.target = features[k].target;
    f.id = std::int64_t(k);
    map.features.push_back(std::move(f));
  }
  return map;
}

LocalMap build_local_map(std::span<const Observation> observations, const LocalMapConfig& config) {
  config.validate();
  return Builder(observations, config).run();
}

}  // namespace echoloc
