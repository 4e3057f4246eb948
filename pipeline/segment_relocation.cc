#include "pipeline/segment_relocation.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "data/odometry.h"
#include "geometry/errors.h"
#include "local_mapping/local_map.h"
#include "relocation/trajectory.h"

namespace echoloc {
namespace {

// The constants of the sources and of the acceptance test (docs/segments.md says what measured
// each).
// The share a right pose is expected to explain, less Z sigmas, to end after the alignment alone:
// on the simulated drives the truth explains 77-88 % of a 10-frame window (150-200 returns) and
// the wrong places the local map proposes 50-69 %; 0.77 - 2 sqrt(0.77 0.23 / 170) = 0.70.
constexpr double kCheapShare = 0.7;
// The last frame's search as a hypothesis generator pairs its first 6 returns (spread round the
// ring) only: on the simulated drives that cut building5's instructions by 11-34 % and the
// corridor's by 3-39 % with the same top-1 successes (4: building5 at 10 frames cost 7 times
// more).
constexpr int kScanGenerators = 6;
// ... first pairing each return only with faces of the kind the local map fused it into, when it
// fused at least this share of the frame's returns (measured: -33 % instructions on the corridor
// at 10 frames, every window's top-1 the same).
constexpr double kScanByKind = 0.6;
// The last frame's exhaustive search keeps every pose within this many matches of its best: a
// sparse frame's best is often a look-alike, and the segment's returns pick the truth among the
// near-best (the corridor's window of frames 100-119: 6.8 s of whole tree became 0.2 s).
constexpr int kRescanDelta = 1;
// Verification again from the refined poses, while that gains returns: a pose whose heading is a
// little off gains as a segment's far vantage points come within their gates (the corridor's
// window 700-739: 35 s of whole tree became 0.1 s).
constexpr int kConvergeRounds = 3;
// The best solutions refined as trajectories (relocation/trajectory.h), a keyframe a metre.
constexpr int kTrajectories = 3;
constexpr double kKeyframeSpacing = 1.0;

void check(const SegmentConfig& segment) {
  if (!(segment.search_below >= 0.0 && segment.search_below <= 1.0))
    throw ConfigError("search_below must be a share of the returns, between 0 and 1");
  if (!(segment.search_margin_sigmas >= 0.0 && segment.search_margin_sigmas <= 10.0))
    throw ConfigError("search_margin_sigmas must be between 0 and 10");
}

SegmentConfig with_sonar(SegmentConfig segment, const RelocationConfig& config) {
  segment.local_map.use(config.sensor);
  segment.local_map.max_range = std::min(segment.local_map.max_range, config.max_range);
  segment.local_map.validate();
  check(segment);
  return segment;
}

bool one_frame(std::span<const Observation> observations) {
  return std::all_of(observations.begin(), observations.end(),
                     [&](const Observation& o) { return o.frame == observations.front().frame; });
}

// The indices of the last frame's observations.
std::vector<int> last_frame(std::span<const Observation> observations) {
  int last = observations.front().frame;
  for (const Observation& o : observations) last = std::max(last, o.frame);
  std::vector<int> indices;
  for (int k = 0; k < static_cast<int>(observations.size()); ++k)
    if (observations[k].frame == last) indices.push_back(k);
  return indices;
}

using Heard = Relocator::TreeOptions::Heard;

// What each return heard, by the local map: a Plane if it supports walls only, a Point if
// corners, edges or cylinders only, else Any.
std::vector<Heard> heard_by_local_map(const LocalMap& local, std::size_t returns) {
  std::vector<unsigned char> kinds(returns, 0);  // bit 0: a wall's support, bit 1: a point's
  for (const LocalFeature& f : local.features)
    for (int k : f.support) kinds[k] |= f.target.type == TargetType::Plane ? 1 : 2;
  std::vector<Heard> heard(returns, Heard::Any);
  for (std::size_t k = 0; k < returns; ++k)
    if (kinds[k] == 1)
      heard[k] = Heard::Plane;
    else if (kinds[k] == 2)
      heard[k] = Heard::Point;
  return heard;
}

// Within the clustering tolerances, doubled: a scan's pose against one refined by a segment.
bool same_place(const Pose2& a, const Pose2& b, const RelocationConfig& c) {
  return std::abs(a.x - b.x) <= 2.0 * c.cluster_xy && std::abs(a.y - b.y) <= 2.0 * c.cluster_xy &&
         std::abs(wrap_angle(a.theta - b.theta)) <= 2.0 * c.cluster_theta;
}

}  // namespace

SegmentRelocator::SegmentRelocator(const FeatureMap& map, const RelocationConfig& config, const SegmentConfig& segment)
    : relocator_(make_scene(map), config), segment_(with_sonar(segment, config)), aligner_(map, segment.align) {}

RelocationResult SegmentRelocator::relocate(std::span<const Observation> observations) const {
  return relocate(observations, true);
}

RelocationResult SegmentRelocator::hypotheses(std::span<const Observation> observations) const {
  return relocate(observations, false);
}

RelocationResult SegmentRelocator::relocate(std::span<const Observation> observations, bool search_rivals) const {
  if (!segment_.use_local_map || one_frame(observations)) return relocator_.relocate(observations);
  const RelocationConfig& config = relocator_.config();
  // One deadline for the whole segment: the sources share what is left.
  const Relocator::Clock::time_point until = relocator_.deadline(Relocator::Clock::now());
  SearchStats stats;
  bool complete = true;
  const auto tally = [&](const RelocationResult& r) {
    stats += r.stats;
    complete = complete && r.complete;
  };
  const auto time_left = [&] {
    complete = complete && Relocator::Clock::now() < until;
    return complete;
  };
  const double n = static_cast<double>(observations.size()), z = segment_.search_margin_sigmas;
  // A rival is a solution at another place: beyond the clustering tolerances and what the
  // segment's odometry may have moved its returns (three sigma of its longest carry).
  double longest = 0.0;
  for (const Observation& o : observations) longest = std::max(longest, o.travelled);
  const CarriedSigma carried = carried_sigma(config.odometry, longest);
  const double apart = 2.0 * config.cluster_xy + 3.0 * carried.position,
               turned = 2.0 * config.cluster_theta + 3.0 * carried.heading;
  const auto elsewhere = [&](const Pose2& a, const Pose2& b) {
    return std::hypot(a.x - b.x, a.y - b.y) > apart || std::abs(wrap_angle(a.theta - b.theta)) > turned;
  };
  // Two places' match counts within Z sigmas of their difference: m1 - m2 < Z sqrt(m1 + m2).
  const auto close = [&](int m1, int m2) { return m1 - m2 < z * std::sqrt(static_cast<double>(m1 + m2)); };
  // The acceptance test (segment_relocation.h): the best explains `share` with confidence (the
  // rival test, `close`, is the other half).
  const auto explains = [&](const RelocationResult& r, double share) {
    if (r.solutions.empty()) return false;
    const double p = r.solutions.front().matches / n;
    return p - z * std::sqrt(p * (1.0 - p) / n) >= share;
  };
  std::optional<Solution> close_rival;  // what a rival search found
  // The best solution elsewhere than the best, among the result's and every verified pose's own
  // (the result keeps only those within Delta of its best).
  const auto rival = [&](const RelocationResult& r, const Relocator::Verified& verified) -> const Solution* {
    if (r.solutions.empty()) return nullptr;
    const Solution* found = nullptr;
    const auto consider = [&](const Solution& s) {
      if (elsewhere(s.pose, r.solutions.front().pose) && (found == nullptr || s.matches > found->matches)) found = &s;
    };
    for (const Solution& s : r.solutions) consider(s);
    for (const auto& list : verified.solutions)
      for (const Solution& s : list) consider(s);
    return found;
  };
  const auto accepted = [&](const RelocationResult& r, double share) { return explains(r, share); };

  // Source 1: hypotheses from the local map aligned with the global one.
  std::vector<Pose2> poses;
  const LocalMap local = build_local_map(observations, segment_.local_map);
  if (local.features.size() >= 2) {
    const RelocationResult aligned = aligner_.align(local.feature_map(), until);
    for (const Solution& s : aligned.solutions) poses.push_back(s.pose);
    tally(aligned);
  }
  Relocator::Verified verified;  // each pose of `poses` is verified once
  RelocationResult result;
  // Every pose so far verified by every return, then again from the refined poses while that gains.
  const auto verify = [&] {
    tally(result);
    result = relocator_.verify(observations, poses, segment_.heading_tolerance, verified);
    for (int round = 0; round < kConvergeRounds && !result.solutions.empty() &&
                        !accepted(result, segment_.search_below) && time_left();
         ++round) {
      std::vector<Pose2> refined;
      for (const Solution& s : result.solutions) refined.push_back(s.pose);
      RelocationResult again = relocator_.verify(observations, refined, segment_.heading_tolerance);
      if (again.solutions.empty() || again.solutions.front().matches <= result.solutions.front().matches) {
        tally(again);
        break;
      }
      poses.insert(poses.end(), refined.begin(), refined.end());
      tally(result);
      result = std::move(again);
    }
  };
  verify();

  // Sources 2 and 3: the last frame's search (a single scan, carried into the last frame like
  // every return) adds its poses.
  const std::vector<int> frame = last_frame(observations);
  const std::vector<Heard> heard = heard_by_local_map(local, observations.size());
  const auto add_scan = [&](std::optional<int> delta, int generators, bool by_kind) {
    std::vector<Observation> returns;
    std::vector<Heard> kinds;  // only for a search by kind
    for (int k : frame) {
      returns.push_back(observations[k]);
      if (by_kind) kinds.push_back(heard[k]);
    }
    Relocator::TreeOptions options;
    options.until = until;
    options.delta = delta;
    options.generators = generators;
    if (by_kind) options.heard = kinds;
    RelocationResult scan = relocator_.relocate(returns, options);
    tally(scan);
    for (const Solution& s : scan.solutions) poses.push_back(s.pose);
    verify();
    if (result.solutions.empty()) result.solutions = scan.solutions;
    return scan;
  };
  if (!accepted(result, kCheapShare) && time_left()) {
    // Where the local map fused most of the frame's returns, its search first pairs them by what
    // they heard: enough if that is accepted, or if the best pose before it is still the best and
    // that search found it too (two sources agreeing).
    const auto fused = std::count_if(frame.begin(), frame.end(), [&](int k) { return heard[k] != Heard::Any; });
    bool done = false;
    if (static_cast<double>(fused) >= kScanByKind * static_cast<double>(frame.size())) {
      const bool had_best = !result.solutions.empty();
      const Pose2 best = had_best ? result.solutions.front().pose : Pose2{};
      const RelocationResult by_kind = add_scan(std::nullopt, kScanGenerators, true);
      done = accepted(result, kCheapShare) || !time_left() ||
             (had_best && same_place(best, result.solutions.front().pose, config) &&
              std::any_of(by_kind.solutions.begin(), by_kind.solutions.end(), [&](const Solution& s) {
                return same_place(s.pose, result.solutions.front().pose, config);
              }));
    }
    if (!done) add_scan(std::nullopt, kScanGenerators, false);
  }
  const auto tree_needed = [&] { return segment_.search_below > 0.0 && !accepted(result, segment_.search_below); };
  if (config.delta < kRescanDelta && !accepted(result, kCheapShare) && tree_needed() && time_left())
    add_scan(kRescanDelta, 0, false);
  // Source 4: the whole tree over every return, bounded by the hypotheses.
  if (tree_needed() && time_left()) {
    tally(result);
    Relocator::TreeOptions options;
    options.seeds = poses;
    options.heading_tolerance = segment_.heading_tolerance;
    options.until = until;
    result = relocator_.relocate(observations, options);
    // The rival test needs a rival search when even the tree's best explains less than a right
    // pose is expected to: a look-alike place may then explain nearly as many returns, and the
    // tree, bounded by the best, never refines it. The search keeps only places elsewhere whose
    // (rigid) match count is close to the best's, and stops at the first: the segment is then
    // ambiguous, that place its rival.
    if (search_rivals && !accepted(result, segment_.search_below) && !result.solutions.empty() && time_left()) {
      const Solution& best = result.solutions.front();
      if (const Solution* known = rival(result, verified); known != nullptr && close(best.matches, known->matches)) {
        close_rival = *known;
      } else {
        // The fewest matches a place elsewhere needs to be close, and three at least: any trial pose
        // explains the two returns that generated it (a best that close to two is close to all).
        int fewest = best.matches + 1;
        while (fewest > 3 && close(best.matches, fewest - 1)) --fewest;
        Relocator::TreeOptions search;
        search.until = until;
        search.rival = Relocator::TreeOptions::Rival{best.pose, apart, turned, fewest};
        RelocationResult found = relocator_.relocate(observations, search);
        tally(found);
        if (!found.solutions.empty()) close_rival = found.solutions.front();
      }
    }
  }
  // The best few refined as trajectories: each keyframe's returns matched and weighed at its own
  // pose, tied to its neighbours by odometry; the answer is the last frame's pose.
  const int k = std::min<int>(kTrajectories, static_cast<int>(result.solutions.size()));
  for (int i = 0; i < k; ++i) {
    Solution& s = result.solutions[i];
    TrajectoryFit fit = refine_trajectory(relocator_.scene(), observations, s.pose, config, kKeyframeSpacing);
    if (fit.matches < config.min_matches) continue;  // a fit that lost its returns is not kept
    s.pose = fit.pose;
    s.matches = fit.matches;
    s.rms = fit.rms;
    s.assignment = std::move(fit.assignment);
    s.trajectory.clear();
    for (std::size_t j = 0; j < fit.keyframes.size(); ++j) s.trajectory.push_back({fit.keyframes[j], fit.travelled[j]});
  }
  std::stable_sort(result.solutions.begin(), result.solutions.begin() + k, [](const Solution& a, const Solution& b) {
    return a.matches > b.matches || (a.matches == b.matches && a.rms < b.rms);
  });
  // A rival place within Z sigmas of the best: the segment is ambiguous, and says so, with the
  // rival among its solutions.
  const Solution* other = close_rival ? &*close_rival : rival(result, verified);
  if (other != nullptr && !result.solutions.empty()) {
    result.ambiguous = close_rival || close(result.solutions.front().matches, other->matches);
    const bool listed = std::any_of(result.solutions.begin(), result.solutions.end(),
                                    [&](const Solution& s) { return same_place(s.pose, other->pose, config); });
    if (result.ambiguous && !listed) result.solutions.push_back(*other);
  }
  result.stats += stats;
  result.complete = result.complete && complete;
  return result;
}

}  // namespace echoloc
