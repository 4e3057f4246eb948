#include "pipeline/segment_relocation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "geometry/errors.h"
#include "local_mapping/local_map.h"

namespace echoloc {
namespace {

SegmentConfig with_sonar(SegmentConfig segment, const RelocationConfig& config) {
  segment.local_map.use(config.sensor);
  segment.local_map.max_range = std::min(segment.local_map.max_range, config.max_range);
  segment.local_map.validate();
  for (const auto& [name, share] :
       {std::pair{"scan_below", segment.scan_below}, {"search_below", segment.search_below}})
    if (!(share >= 0.0 && share <= 1.0))
      throw ConfigError(std::string(name) + " must be a share of the returns, between 0 and 1");
  if (segment.scan_frames < 0) throw ConfigError("scan_frames must be zero or more");
  if (segment.rescan_delta < 0) throw ConfigError("rescan_delta must be zero or more");
  if (!(segment.scan_by_kind >= 0.0))
    throw ConfigError("scan_by_kind must be a share of the returns, 0 or more (above 1: never)");
  if (segment.scan_generators != 0 && (segment.scan_generators < 2 || segment.scan_generators > 1000))
    throw ConfigError("scan_generators must be 0 or between 2 and 1000");
  if (segment.converge_rounds < 0 || segment.converge_rounds > 100)
    throw ConfigError("converge_rounds must be between 0 and 100");
  if (!(segment.search_margin_sigmas >= 0.0 && segment.search_margin_sigmas <= 10.0))
    throw ConfigError("search_margin_sigmas must be between 0 and 10");
  return segment;
}

bool one_frame(std::span<const Observation> observations) {
  return std::all_of(observations.begin(), observations.end(),
                     [&](const Observation& o) { return o.frame == observations.front().frame; });
}

// The indices of the observations of up to `count` frames: the last frame's, then the
// others' with the most returns first (among equals, the later frame: its returns carry the
// least odometry).
std::vector<std::vector<int>> scan_frames(std::span<const Observation> observations, int count) {
  std::map<int, std::vector<int>, std::greater<>> by_frame;
  for (int k = 0; k < static_cast<int>(observations.size()); ++k) by_frame[observations[k].frame].push_back(k);
  std::vector<std::vector<int>> frames;
  for (auto& [frame, indices] : by_frame) frames.push_back(std::move(indices));
  std::stable_sort(frames.begin() + 1, frames.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  frames.resize(std::min<std::size_t>(frames.size(), std::max(0, count)));
  return frames;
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
  if (!segment_.use_local_map || one_frame(observations)) return relocator_.relocate(observations);
  // One deadline for the whole segment: the searches of stages 2 and 3 share what is left.
  const Relocator::Clock::time_point until = relocator_.deadline(Relocator::Clock::now());
  const auto explains = [&](const RelocationResult& r, double share) {
    return !r.solutions.empty() && r.solutions.front().matches >= share * static_cast<double>(observations.size());
  };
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
  // Stage 1: hypotheses from the local map aligned with the global one, verified by every
  // return of the segment.
  std::vector<Pose2> poses;
  const LocalMap local = build_local_map(observations, segment_.local_map);
  if (local.features.size() >= 2) {
    const RelocationResult aligned = aligner_.align(local.feature_map(), until);
    for (const Solution& s : aligned.solutions) poses.push_back(s.pose);
    tally(aligned);
  }
  Relocator::Verified verified;  // each pose of `poses` is verified once
  RelocationResult result = relocator_.verify(observations, poses, segment_.heading_tolerance, verified);
  // Stage 2: too little explained, so the interpretation tree over one frame's returns (a
  // single scan, carried into the last frame like every return) adds its poses, verified with
  // the others; the last frame, then the fullest others, until enough is explained.
  const std::vector<Heard> heard = heard_by_local_map(local, observations.size());
  const auto add_scan = [&](const std::vector<int>& frame, std::optional<int> delta, int generators, bool by_kind) {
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
    const RelocationResult scan = relocator_.relocate(returns, options);
    tally(scan);
    for (const Solution& s : scan.solutions) poses.push_back(s.pose);
    tally(result);
    result = relocator_.verify(observations, poses, segment_.heading_tolerance, verified);
    if (result.solutions.empty()) result.solutions = scan.solutions;
    return scan;
  };
  // Whether a frame's search found the pose best verified so far too.
  const auto found_best = [&](const RelocationResult& scan) {
    return std::any_of(scan.solutions.begin(), scan.solutions.end(), [&](const Solution& s) {
      return same_place(s.pose, result.solutions.front().pose, relocator_.config());
    });
  };
  // A frame's tree pairs its first scan_generators returns only: its poses are hypotheses.
  const std::vector<std::vector<int>> frames = scan_frames(observations, segment_.scan_frames);
  for (const std::vector<int>& frame : frames) {
    if (explains(result, segment_.scan_below) || !time_left()) break;
    // Where the local map fused enough of the frame's returns, its search first pairs them by
    // what they heard: it ends stage 2 if that explains enough, or if the best pose before it
    // is still the best and that search found it too (two sources agreeing).
    const auto fused = std::count_if(frame.begin(), frame.end(), [&](int k) { return heard[k] != Heard::Any; });
    if (static_cast<double>(fused) >= segment_.scan_by_kind * static_cast<double>(frame.size())) {
      const bool had_best = !result.solutions.empty();
      const Pose2 best = had_best ? result.solutions.front().pose : Pose2{};
      const RelocationResult by_kind = add_scan(frame, std::nullopt, segment_.scan_generators, true);
      if (explains(result, segment_.scan_below) || !time_left()) break;
      if (had_best && same_place(best, result.solutions.front().pose, relocator_.config()) && found_best(by_kind))
        break;
    }
    // The frame's own search found the best pose too: more frames would only confirm it.
    if (found_best(add_scan(frame, std::nullopt, segment_.scan_generators, false))) break;
  }
  // The whole tree is needed unless the best pose explains search_below of the returns with
  // confidence (search_margin_sigmas binomial standard deviations).
  const auto tree_needed = [&] {
    if (segment_.search_below <= 0.0) return false;
    if (result.solutions.empty()) return true;
    const double n = static_cast<double>(observations.size()), p = result.solutions.front().matches / n;
    return p - segment_.search_margin_sigmas * std::sqrt(p * (1.0 - p) / n) < segment_.search_below;
  };
  // Refinement stops after refine_rounds re-matches, but a segment's pose whose heading is a
  // little off gains returns round by round as its far vantage points come within r_e (as ICP
  // does): before the whole tree is judged needed, the verified solutions are verified again
  // from their refined poses, while that gains their best returns (converge_rounds).
  for (int round = 0; round < segment_.converge_rounds && !result.solutions.empty() && tree_needed() && time_left();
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
  // Still too little to skip the whole tree: the last frame's search again, exhaustive this
  // time and its near-best poses kept too (rescan_delta), for the segment's returns to choose
  // from.
  if (!frames.empty() && segment_.rescan_delta > relocator_.config().delta && !explains(result, segment_.scan_below) &&
      tree_needed() && time_left())
    add_scan(frames.front(), segment_.rescan_delta, 0, false);
  // Stage 3: still too little, so the whole tree over every return, bounded by the hypotheses.
  if (tree_needed() && time_left()) {
    tally(result);
    Relocator::TreeOptions options;
    options.seeds = poses;
    options.heading_tolerance = segment_.heading_tolerance;
    options.until = until;
    result = relocator_.relocate(observations, options);
  }
  result.stats += stats;
  result.complete = result.complete && complete;
  return result;
}

}  // namespace echoloc
