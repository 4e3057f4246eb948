#include "pipeline/segment_relocation.h"

#include <algorithm>
#include <thread>

#include "geometry/errors.h"
#include "local_mapping/local_map.h"

namespace echoloc {
namespace {

SegmentConfig with_sonar(SegmentConfig segment, const RelocationConfig& config) {
  segment.local_map.beta = config.beta;
  segment.local_map.max_range = std::min(segment.local_map.max_range, config.max_range);
  segment.local_map.validate();
  if (!(segment.search_below >= 0.0 && segment.search_below <= 1.0))
    throw ConfigError("search_below must be a share of the returns, between 0 and 1");
  return segment;
}

bool one_frame(std::span<const Observation> observations) {
  return std::all_of(observations.begin(), observations.end(),
                     [&](const Observation& o) { return o.frame == observations.front().frame; });
}

void add(SearchStats& total, const SearchStats& s) {
  total.pairings += s.pairings;
  total.constraint_passed += s.constraint_passed;
  total.trial_poses += s.trial_poses;
  total.feasible_poses += s.feasible_poses;
  total.refined += s.refined;
}

}  // namespace

SegmentRelocator::SegmentRelocator(const FeatureMap& map, const RelocationConfig& config, const SegmentConfig& segment)
    : relocator_(make_scene(map), config), segment_(with_sonar(segment, config)), aligner_(map, segment.align) {}

RelocationResult SegmentRelocator::relocate(std::span<const Observation> observations) const {
  if (!segment_.use_local_map || one_frame(observations)) return relocator_.relocate(observations);
  // Hypotheses from the interpretation tree over the last frame's returns (a single scan),
  // on a second thread when there is one, while the local map is built and aligned.
  RelocationResult scan;
  const auto search_last_scan = [&] {
    const int last_frame = std::max_element(observations.begin(), observations.end(), [](const auto& a, const auto& b) {
                             return a.frame < b.frame;
                           })->frame;
    std::vector<Observation> last;
    for (const Observation& o : observations)
      if (o.frame == last_frame) last.push_back(o);
    scan = relocator_.relocate(last);
  };
  std::jthread scan_thread;
  const bool two_threads = relocator_.config().threads != 1 && std::thread::hardware_concurrency() > 1;
  if (segment_.scan_hypotheses && two_threads) scan_thread = std::jthread(search_last_scan);
  // Hypotheses from the local map aligned with the global one.
  std::vector<Pose2> poses;
  SearchStats stats;
  bool complete = true;
  const LocalMap local = build_local_map(observations, segment_.local_map);
  if (local.features.size() >= 2) {
    const RelocationResult aligned = aligner_.align(local.feature_map());
    for (const Solution& s : aligned.solutions) poses.push_back(s.pose);
    add(stats, aligned.stats);
    complete = aligned.complete;
  }
  if (scan_thread.joinable()) {
    scan_thread.join();
  } else if (segment_.scan_hypotheses || poses.empty()) {
    search_last_scan();
  }
  for (const Solution& s : scan.solutions) poses.push_back(s.pose);
  add(stats, scan.stats);
  complete = complete && scan.complete;
  // Every return of the segment decides between them.
  RelocationResult result = relocator_.verify(observations, poses, segment_.heading_tolerance);
  if (result.solutions.empty()) result.solutions = scan.solutions;
  // Hypotheses that explain too little: the whole tree, unless the deadline has passed.
  if (complete && (result.solutions.empty() ||
                   result.solutions.front().matches < segment_.search_below * static_cast<double>(observations.size()))) {
    add(stats, result.stats);
    result = relocator_.relocate(observations, poses, segment_.heading_tolerance);
  }
  add(result.stats, stats);
  result.complete = result.complete && complete;
  return result;
}

}  // namespace echoloc
