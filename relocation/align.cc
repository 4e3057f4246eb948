// Map-vs-map alignment, Algorithm 1 over feature pairs: see relocation/align.h.
#include "relocation/align.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <string>
#include <utility>

#include "geometry/errors.h"
#include "relocation/align_features.h"
#include "relocation/align_refine.h"
#include "relocation/cluster.h"
#include "relocation/deadline.h"

namespace echoloc {

void validate(const AlignConfig& c) {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw ConfigError(std::string("align: ") + what);
  };
  const double half_pi = std::numbers::pi / 2.0;
  require(std::isfinite(c.position_tolerance) && c.position_tolerance > 0.0, "position_tolerance must be > 0 (metres)");
  require(std::isfinite(c.angle_tolerance) && c.angle_tolerance > 0.0 && c.angle_tolerance < half_pi,
          "angle_tolerance must be in (0, pi/2) radians");
  require(std::isfinite(c.radius_tolerance) && c.radius_tolerance >= 0.0, "radius_tolerance must be >= 0 (metres)");
  require(std::isfinite(c.min_crossing_angle) && c.min_crossing_angle > 0.0 && c.min_crossing_angle <= half_pi,
          "min_crossing_angle must be in (0, pi/2] radians");
  require(std::isfinite(c.max_pair_distance) && c.max_pair_distance > 0.0, "max_pair_distance must be > 0 (metres)");
  require(c.min_matches >= 2, "min_matches must be >= 2 (a pairing matches two features)");
  require(c.delta >= 0, "delta must be >= 0");
  require(std::isfinite(c.cluster_x) && c.cluster_x >= 0.0, "cluster_x must be >= 0 (metres)");
  require(std::isfinite(c.cluster_y) && c.cluster_y >= 0.0, "cluster_y must be >= 0 (metres)");
  require(std::isfinite(c.cluster_theta) && c.cluster_theta >= 0.0, "cluster_theta must be >= 0 (radians)");
  require(c.max_solutions >= 1, "max_solutions must be >= 1");
  require(std::isfinite(c.loss_scale) && c.loss_scale >= 0.0, "loss_scale must be >= 0 (metres)");
  require(std::isfinite(c.deadline_ms) && c.deadline_ms >= 0.0, "deadline_ms must be >= 0 (0: no deadline)");
  require(c.spare_features >= -1, "spare_features must be -1 (every pair) or >= 0");
  require(c.pair_features >= 0, "pair_features must be >= 0 (0: every local feature)");
}

namespace {
using namespace alignment;
constexpr double kPi = std::numbers::pi;

// The rotation carrying the unit vector u onto the unit vector v.
Rigid rotation_onto(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return {u.dot(v), cross(u, v), Eigen::Vector2d::Zero()};
}

// `rotation` followed by the translation that carries the local point onto the global one.
Rigid through(Rigid rotation, const Eigen::Vector2d& local, const Eigen::Vector2d& global) {
  rotation.t = global - rotation.rotate(local);
  return rotation;
}

void check_map(const std::vector<Item>& items, const char* which) {
  if (items.empty()) throw InputError(std::string("align: the ") + which + " map has no features");
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Item& it = items[k];
    const auto fail = [&](const char* problem) {
      throw InputError(std::string("align: ") + which + " map: feature " + std::to_string(k) + ": " + problem);
    };
    if (!it.a.allFinite() || !it.b.allFinite() || !std::isfinite(it.radius)) fail("not finite");
    if (it.plane() && !(it.length > 0.0)) fail("plane has zero length");
    if (it.type == TargetType::Cylinder && !(it.radius > 0.0)) fail("radius <= 0");
  }
}

// The constants of the binary constraints, computed once.
struct PairLimits {
  explicit PairLimits(const AlignConfig& config)
      : distance(2.0 * config.position_tolerance),
        cos_double_angle(4.0 * config.angle_tolerance >= kPi ? -1.0 : std::cos(2.0 * 2.0 * config.angle_tolerance)),
        sin_crossing(std::sin(config.min_crossing_angle)) {}
  double distance;          // point pairs, point-to-line distances: 2 x position_tolerance
  double cos_double_angle;  // plane pairs: cos of twice 2 x angle_tolerance (angles modulo pi)
  double sin_crossing;      // plane pairs: sin(min_crossing_angle)
};

// ----------------------------------------------------------- step 1: transform generation
// Each returns the number of trial transforms written to `out` (0 if the binary constraint
// fails).

// Point + point: one transform, the rotation of the local pair's direction onto the global
// pair's, their midpoints coinciding. (The distance constraint is applied by the neighbour
// window.)
int point_point(const Item& li, const Item& lj, const Item& gp, const Item& gq, Rigid* out) {
  const Eigen::Vector2d u = (lj.a - li.a).normalized(), v = (gq.a - gp.a).normalized();
  out[0] = through(rotation_onto(u, v), 0.5 * (li.a + lj.a), 0.5 * (gp.a + gq.a));
  return 1;
}

// Where a segment lies along its line, as the interval [lo, hi] of signed positions along its
// direction measured from a point x on the line.
struct Span {
  double lo, hi;
};
Span span_from(const Item& segment, const Eigen::Vector2d& x) {
  const double lo = (segment.a - x).dot(segment.dir);
  return {lo, lo + segment.length};
}

// Does the global span contain the local one, within `slack`, once the local direction is
// carried onto `sign` times the global direction? (A local plane is a piece of its global one.)
bool contains(const Span& global, const Span& local, double sign, double slack) {
  if (sign > 0.0) return global.lo <= local.lo + slack && global.hi >= local.hi - slack;
  return global.lo <= -local.hi + slack && global.hi >= -local.lo - slack;
}

// Plane + plane: the angle between the planes must agree modulo pi; up to two transforms, one
// per sign of the (unoriented) line direction, carrying the local intersection onto the
// global one. A sign is kept only if both local segments lie within their global segments
// (positions along each line measured from the intersection).
int plane_plane(const Item& li, const Item& lj, const Item& gp, const Item& gq, const PairLimits& limits, Rigid* out) {
  // Angles modulo pi compare as doubled angles: cos 2(a - b) >= cos 2 tol.
  const double lc = li.dir.dot(lj.dir), ls = cross(li.dir, lj.dir);
  const double gc = gp.dir.dot(gq.dir), gs = cross(gp.dir, gq.dir);
  if (std::abs(gs) < limits.sin_crossing) return 0;
  const double cos_double_difference = (lc * lc - ls * ls) * (gc * gc - gs * gs) + 4.0 * lc * ls * gc * gs;
  if (cos_double_difference < limits.cos_double_angle) return 0;
  const Eigen::Vector2d local_x = line_intersection(li, lj), global_x = line_intersection(gp, gq);
  const Span si = span_from(li, local_x), sj = span_from(lj, local_x);
  const Span sp = span_from(gp, global_x), sq = span_from(gq, global_x);
  // With i carried onto +p, j lands on +q or -q as the relative angles' cosines agree or not.
  const double j_sign = lc * gc + ls * gs >= 0.0 ? 1.0 : -1.0;
  int n = 0;
  for (double sign : {1.0, -1.0}) {
    if (!contains(sp, si, sign, limits.distance) || !contains(sq, sj, sign * j_sign, limits.distance)) {
      continue;
    }
    // The rotation of i onto p, then half of the residual rotation of j onto q (mod pi): the
    // average of the two rotations.
    const Rigid ip = rotation_onto(li.dir, sign * gp.dir);
    const Eigen::Vector2d j = ip.rotate(lj.dir);
    double c = j.dot(gq.dir), s = cross(j, gq.dir);
    if (c < 0.0) c = -c, s = -s;
    const Eigen::Vector2d half = Eigen::Vector2d(1.0 + c, s).normalized();
    const Rigid rotation{ip.c * half.x() - ip.s * half.y(), ip.s * half.x() + ip.c * half.y(), Eigen::Vector2d::Zero()};
    out[n++] = through(rotation, local_x, global_x);
  }
  return n;
}

// Point + plane: the plane's direction fixes the rotation up to its sign, the point the
// translation. A sign is kept only if the point's signed distance to the line agrees and the
// local segment lies within the global one (positions along the line measured from the
// point's foot).
int point_plane(const Item& point_l, const Item& plane_l, const Item& point_g, const Item& plane_g,
                const PairLimits& limits, Rigid* out) {
  const double h_local = cross(plane_l.dir, point_l.a - plane_l.a);
  const double h_global = cross(plane_g.dir, point_g.a - plane_g.a);
  const Span local_span = span_from(plane_l, point_l.a), global_span = span_from(plane_g, point_g.a);
  int n = 0;
  for (double sign : {1.0, -1.0}) {
    if (std::abs(sign * h_local - h_global) > limits.distance) continue;
    if (!contains(global_span, local_span, sign, limits.distance)) continue;
    out[n++] = through(rotation_onto(plane_l.dir, sign * plane_g.dir), point_l.a, point_g.a);
  }
  return n;
}

int generate_transforms(const Item& li, const Item& lj, const Item& gp, const Item& gq, const PairLimits& limits,
                        Rigid* out) {
  if (!li.plane() && !lj.plane()) return point_point(li, lj, gp, gq, out);
  if (li.plane() && lj.plane()) return plane_plane(li, lj, gp, gq, limits, out);
  if (lj.plane()) return point_plane(li, lj, gp, gq, limits, out);
  return point_plane(lj, li, gq, gp, limits, out);
}

// The global types a local feature may be paired with.
struct Types {
  std::array<TargetType, 2> type;
  int count;
  const TargetType* begin() const { return type.data(); }
  const TargetType* end() const { return type.data() + count; }
};
Types types_for(const Item& local, const AlignConfig& config) {
  if (local.is_point_type() && config.corner_matches_edge) {
    return {{TargetType::Corner, TargetType::Edge}, 2};
  }
  return {{local.type, local.type}, 1};
}

// ----------------------------------------------------------------------------- the search

// The local features that generate hypotheses, ascending: all of them (m = 0 or m >= n), or the
// m most distinctive (AlignConfig::pair_features).
std::vector<int> distinctive(const std::vector<Item>& items, int m) {
  std::vector<int> all(items.size());
  std::iota(all.begin(), all.end(), 0);
  if (m <= 0 || m >= int(items.size())) return all;
  const auto rank = [&](int k) {
    const Item& it = items[k];
    return it.plane() ? 0 : it.type == TargetType::Corner ? 1 : it.type == TargetType::Cylinder ? 2 : 3;
  };
  std::stable_sort(all.begin(), all.end(), [&](int u, int v) {
    if (rank(u) != rank(v)) return rank(u) < rank(v);
    return items[u].plane() && items[u].length > items[v].length;
  });
  all.resize(std::size_t(m));
  std::sort(all.begin(), all.end());
  return all;
}

class Search {
 public:
  Search(const GlobalIndex& global, const std::vector<Item>& local, const AlignConfig& config)
      : global_(global),
        local_(local),
        config_(config),
        tolerances_(config),
        limits_(config),
        matcher_(global, local, tolerances_),
        solutions_(config.min_matches, config.delta) {
    Eigen::AlignedBox2d box;
    for (const Item& it : local) {
      box.extend(it.a);
      box.extend(it.b);
    }
    corners_ = {box.corner(Eigen::AlignedBox2d::BottomLeft), box.corner(Eigen::AlignedBox2d::BottomRight),
                box.corner(Eigen::AlignedBox2d::TopLeft), box.corner(Eigen::AlignedBox2d::TopRight)};
    centre_ = box.center();
  }

  // Steps 1-4 over the pairs of local features up to max_pair_distance apart. Every pair
  // (spare_features = -1), the most spread (best-conditioned) first, so that N rises early and
  // wrong hypotheses leave matching after few misses: the order does not change which
  // solutions survive (those with K >= the final N), only the deadline's cut and which of
  // near-identical hypotheses is refined. Or (spare_features >= 0) Algorithm 1's pigeonhole
  // bound: pairs among the first n - N + 2 + spares local features, as N rises.
  void run(std::chrono::steady_clock::time_point until) {
    const auto expired = [&] {
      if (until != std::chrono::steady_clock::time_point::max() && std::chrono::steady_clock::now() > until)
        result_.complete = false;
      return !result_.complete;
    };
    const int n = int(local_.size());
    const auto near = [&](int i, int j) { return distance(local_[i], local_[j]) <= config_.max_pair_distance; };
    if (config_.spare_features >= 0) {
      const auto bound = [&] { return std::min(n, n - solutions_.needed() + 2 + config_.spare_features); };
      for (int i = 0; i + 1 < bound(); ++i)
        for (int j = i + 1; j < bound(); ++j)
          if (near(i, j)) {
            if (expired()) return;
            pair_features(i, j);
          }
      return;
    }
    std::vector<std::pair<double, std::pair<int, int>>> pairs;
    const std::vector<int> generators = distinctive(local_, config_.pair_features);
    for (std::size_t u = 0; u < generators.size(); ++u)
      for (std::size_t v = u + 1; v < generators.size(); ++v) {
        const int i = generators[u], j = generators[v];
        if (near(i, j)) pairs.push_back({-(local_[i].centre() - local_[j].centre()).norm(), {i, j}});
      }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [spread, ij] : pairs) {
      if (expired()) return;
      pair_features(ij.first, ij.second);
    }
  }

  // Step 5.
  RelocationResult finish() {
    result_.solutions = cluster_and_evaluate(solutions_.take());
    return std::move(result_);
  }

 private:
  // Step 1 for the local pair (i, j): every global pair (p, q) of compatible types passing
  // the binary constraints, found in the global pair tables (sorted by pair_key).
  void pair_features(int i, int j) {
    const Item& li = local_[i];
    const Item& lj = local_[j];
    const double tol2 = limits_.distance;
    const bool points = !li.plane() && !lj.plane(), planes = li.plane() && lj.plane();
    if (points && (li.a - lj.a).norm() < tol2) return;  // too close to fix a rotation
    if (planes && std::abs(cross(li.dir, lj.dir)) < limits_.sin_crossing) {
      return;  // near-parallel: the translation along the planes is free
    }
    // Binary constraints as windows on the keys: distances (point to point, point to line)
    // agree within 2 x tolerance; excesses beyond a global segment are at most the local ones
    // + 2 x tolerance (a local plane is a piece of its global plane).
    const PairKey local_key = pair_key(li, lj);
    const double key_lo = planes ? -1.0 : local_key.key - tol2;
    const double key_hi = local_key.key + tol2;
    const double extra_hi = local_key.extra + tol2;

    const auto& globals = global_.items();
    Rigid poses[2];
    for (TargetType tp : types_for(li, config_)) {
      for (TargetType tq : types_for(lj, config_)) {
        const auto table = global_.pairs(tp, tq);
        const auto first = std::lower_bound(table.begin(), table.end(), key_lo,
                                            [](const GlobalPair& pair, double k) { return pair.key < k; });
        const auto last =
            std::upper_bound(first, table.end(), key_hi, [](double k, const GlobalPair& pair) { return k < pair.key; });
        for (auto it = first; it != last; ++it) {
          ++result_.stats.pairings;
          if (it->extra > extra_hi) continue;
          const Item& gp = globals[it->p];
          const Item& gq = globals[it->q];
          if (!compatible(li, gp, tolerances_) || !compatible(lj, gq, tolerances_)) continue;
          const int count = generate_transforms(li, lj, gp, gq, limits_, poses);
          if (count == 0) continue;
          ++result_.stats.constraint_passed;
          result_.stats.trial_poses += count;
          for (int k = 0; k < count; ++k) {
            if (feasible(poses[k], li, gp, lj, gq)) test_hypothesis(poses[k], {i, j});
          }
        }
      }
    }
  }

  // Step 2: the pairing itself must match at its trial pose.
  bool feasible(const Rigid& pose, const Item& li, const Item& gp, const Item& lj, const Item& gq) {
    if (!std::isfinite(pose.c) || !std::isfinite(pose.s) || !pose.t.allFinite()) return false;
    if (match_score(transformed(li, pose), gp, tolerances_) < 0.0) return false;
    if (match_score(transformed(lj, pose), gq, tolerances_) < 0.0) return false;
    ++result_.stats.feasible_poses;
    return true;
  }

  // Steps 3 and 4: match, refine if K >= N, keep and prune by N and Delta. `pair`: the local
  // features that generated the pose (they match there: step 2).
  // A hypothesis that moves no local feature by more than half the position tolerance from an
  // already refined pose would match the same features and refine to the same pose: it takes
  // that outcome without matching again (its residuals there are below noise + tol / 2 < tol).
  void test_hypothesis(const Rigid& pose, std::array<int, 2> pair) {
    const double half_tol = 0.5 * config_.position_tolerance;
    for (const auto& [refined_pose, refined] : refined_list_) {
      // The centre's displacement is a lower bound: a cheap rejection first.
      if ((pose.apply(centre_) - refined_pose.apply(centre_)).squaredNorm() > half_tol * half_tol) {
        continue;
      }
      if (displacement(pose, refined_pose) <= half_tol) {
        solutions_.add(*refined);
        return;
      }
    }
    const std::vector<Match> matched = matcher_.match(pose, solutions_.needed(), pair);
    if (int(matched.size()) < solutions_.needed()) return;
    solutions_.add(refine_least_squares(pose.pose(), matched));
  }

  // The largest distance a local feature moves between the two transforms (attained at a
  // corner of the local map's bounding box: the displacement is convex in the position).
  double displacement(const Rigid& u, const Rigid& v) const {
    double worst = 0.0;
    for (const Eigen::Vector2d& corner : corners_) {
      worst = std::max(worst, (u.apply(corner) - v.apply(corner)).squaredNorm());
    }
    return std::sqrt(worst);
  }

  // Step 4: least squares from the matched features, re-matched at the refined pose (up to
  // three rounds, until the assignment is stable). Cached by the step-3 assignment.
  const Solution& refine_least_squares(const Pose2& start, std::vector<Match> assignment) {
    std::vector<std::pair<int, int>> key;
    for (const Match& m : assignment) key.emplace_back(m.observation, m.target);
    const auto cached = refined_.find(key);
    if (cached != refined_.end()) return cached->second;

    ++result_.stats.refined;
    Pose2 pose = start;
    for (int round = 0; round < 3; ++round) {
      std::vector<PointTerm> points;
      std::vector<LineTerm> lines;
      for (const Match& m : assignment) {
        const Item& l = local_[m.observation];
        const Item& g = global_.items()[m.target];
        if (!l.plane()) {
          points.push_back({l.a, g.a});
          continue;
        }
        const Eigen::Vector2d n(-g.dir.y(), g.dir.x());
        lines.push_back({l.a, n, n.dot(g.a)});
        lines.push_back({l.b, n, n.dot(g.a)});
      }
      pose = refine_pose(pose, points, lines, config_.loss_scale);
      std::vector<Match> rematched = matcher_.match(Rigid::of(pose), 0);
      const bool stable = std::equal(
          rematched.begin(), rematched.end(), assignment.begin(), assignment.end(),
          [](const Match& u, const Match& v) { return u.observation == v.observation && u.target == v.target; });
      assignment = std::move(rematched);
      if (stable) break;
    }
    Solution s;
    s.pose = pose;
    s.assignment = std::move(assignment);
    evaluate(s);
    const Solution& stored = refined_.emplace(std::move(key), std::move(s)).first->second;
    refined_list_.emplace_back(Rigid::of(stored.pose), &stored);
    return stored;
  }

  // Residuals of the assignment at the solution's pose, K and rms.
  void evaluate(Solution& s) const {
    double sum = 0.0;
    for (Match& m : s.assignment) {
      m.residual = match_residual(transformed(local_[m.observation], s.pose), global_.items()[m.target]);
      sum += m.residual * m.residual;
    }
    s.matches = int(s.assignment.size());
    s.rms = s.assignment.empty() ? 0.0 : std::sqrt(sum / double(s.assignment.size()));
  }

  // Step 5: relocation's clustering (relocation/cluster.h), then each cluster's residuals
  // re-evaluated at its mean pose and the clusters ranked again by matches, then rms.
  std::vector<Solution> cluster_and_evaluate(std::vector<Solution> all) const {
    std::vector<Solution> ranked = cluster_and_rank(
        std::move(all), ClusterTolerances{config_.cluster_x, config_.cluster_y, config_.cluster_theta, 0});
    for (Solution& s : ranked) evaluate(s);
    std::stable_sort(ranked.begin(), ranked.end(), better);
    if (int(ranked.size()) > config_.max_solutions) ranked.resize(config_.max_solutions);
    return ranked;
  }

  const GlobalIndex& global_;
  const std::vector<Item>& local_;
  const AlignConfig& config_;
  const Tolerances tolerances_;
  const PairLimits limits_;
  Matcher matcher_;
  SolutionSet solutions_;  // N, raised as better solutions appear, and the solutions kept
  // Every refinement, by its step-3 assignment and by its refined pose.
  std::map<std::vector<std::pair<int, int>>, Solution> refined_;
  std::vector<std::pair<Rigid, const Solution*>> refined_list_;
  // The local map's bounding box: its corners and centre.
  std::array<Eigen::Vector2d, 4> corners_;
  Eigen::Vector2d centre_;
  RelocationResult result_;
};

}  // namespace

namespace {

const AlignConfig& validated(const AlignConfig& config) {
  validate(config);
  return config;
}

std::vector<Item> checked_items(const FeatureMap& map, const char* which) {
  std::vector<Item> items = items_of(map);
  check_map(items, which);
  return items;
}

GlobalIndex make_index(std::vector<Item> global, double reach, const AlignConfig& config) {
  return GlobalIndex(std::move(global), reach, config.min_crossing_angle, config.position_tolerance,
                     std::max(1.0, 4.0 * config.position_tolerance));
}

RelocationResult run(const GlobalIndex& index, const std::vector<Item>& local, const AlignConfig& config,
                     std::chrono::steady_clock::time_point until) {
  Search search(index, local, config);
  search.run(until);
  return search.finish();
}

}  // namespace

RelocationResult align(const FeatureMap& global, const FeatureMap& local, const AlignConfig& config) {
  const auto start = std::chrono::steady_clock::now();  // the deadline counts the indexing too
  validate(config);
  std::vector<Item> global_items = checked_items(global, "global");
  const std::vector<Item> local_items = checked_items(local, "local");

  // Global pairs farther apart than any local pair used (+ 2 x tolerance) can never be paired.
  Eigen::AlignedBox2d local_box;
  for (const Item& it : local_items) {
    local_box.extend(it.a);
    local_box.extend(it.b);
  }
  const double reach =
      std::min(local_box.diagonal().norm(), config.max_pair_distance) + 2.0 * config.position_tolerance;
  return run(make_index(std::move(global_items), reach, config), local_items, config,
             deadline_after(start, config.deadline_ms));
}

Aligner::Aligner(const FeatureMap& global, const AlignConfig& config)
    : config_(validated(config)),
      index_(std::make_unique<const GlobalIndex>(make_index(
          checked_items(global, "global"), config.max_pair_distance + 2.0 * config.position_tolerance, config))) {}

Aligner::~Aligner() = default;
Aligner::Aligner(Aligner&&) noexcept = default;

RelocationResult Aligner::align(const FeatureMap& local, std::chrono::steady_clock::time_point until) const {
  until = std::min(until, deadline_after(std::chrono::steady_clock::now(), config_.deadline_ms));
  return run(*index_, checked_items(local, "local"), config_, until);
}

}  // namespace echoloc
