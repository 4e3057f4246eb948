#include "pipeline/segment_relocation.h"

#include <algorithm>

#include "local_mapping/local_map.h"

namespace echoloc {
namespace {

SegmentConfig with_sonar(SegmentConfig segment, const RelocationConfig& config) {
  segment.local_map.beta = config.beta;
  segment.local_map.max_range = std::min(segment.local_map.max_range, config.max_range);
  segment.local_map.validate();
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
  RelocationResult result;
  const LocalMap local = build_local_map(observations, segment_.local_map);
  if (local.features.size() >= 2) {
    const RelocationResult aligned = aligner_.align(local.feature_map());
    std::vector<Pose2> poses;
    for (const Solution& s : aligned.solutions) poses.push_back(s.pose);
    result = relocator_.verify(observations, poses, segment_.heading_tolerance);
    add(result.stats, aligned.stats);
    result.complete = result.complete && aligned.complete;
  }
  if (result.solutions.empty() && segment_.fallback_search) {
    // Single-scan fallback: the search over the last frame's returns proposes the poses, and
    // every return of the segment verifies them.
    const int last_frame = std::max_element(observations.begin(), observations.end(), [](const auto& a, const auto& b) {
                             return a.frame < b.frame;
                           })->frame;
    std::vector<Observation> last;
    for (const Observation& o : observations)
      if (o.frame == last_frame) last.push_back(o);
    const RelocationResult scan = relocator_.relocate(last);
    std::vector<Pose2> poses;
    for (const Solution& s : scan.solutions) poses.push_back(s.pose);
    const SearchStats before = result.stats;
    result = relocator_.verify(observations, poses, segment_.heading_tolerance);
    if (result.solutions.empty()) result.solutions = scan.solutions;
    result.complete = scan.complete;
    add(result.stats, before);
    add(result.stats, scan.stats);
  }
  return result;
}

}  // namespace echoloc
