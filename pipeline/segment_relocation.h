#pragma once
// Segment (multi-vantage) relocation: where the robot is at the last frame of a trajectory
// segment, from all the segment's returns carried into that frame by odometry.
//
// Hypothesis sources are tried in order of cost, each one's poses verified by every return of
// the segment (steps 3-5 of Algorithm 1, each return gated by the odometry it carried:
// relocation/config.h), and one acceptance test decides whether to stop (docs/segments.md):
//
//   local   = build_local_map(observations)               // local_mapping/
//   sources = [ align(global map, local),                  // relocation/align.h: feature pairs
//               the last frame's search, from 6 of its     // a single scan's interpretation
//                 returns (first paired by what the local   //   tree, a hypothesis generator
//                 map heard them as, if it fused most),
//               the last frame's exhaustive search, its    // its near-best too (Delta = 1)
//                 near-best poses kept,
//               the whole tree over every return, bounded  // Relocator::relocate with seeds
//                 by every pose so far ]
//   for source in sources:
//     poses  += source()
//     result  = verify(observations, poses)                 // every return, again from the refined
//                                                           // poses while that gains (kConverge)
//     stop if accepted(result)
//   the best few solutions refined as trajectories          // relocation/trajectory.h
//
// accepted(result): the best pose explains the returns with confidence:
//   - its share p of the n returns, less Z binomial standard deviations, p - Z sqrt(p (1 - p) / n),
//     reaches the share a right pose is expected to explain: search_below before the whole tree
//     (the last source is accepted as it comes), and kCheapShare = 0.7 to end after the
//     alignment alone;
//   - and the segment says whether a rival place (the best solution elsewhere, among every pose
//     verified) comes within Z standard deviations of the difference of two counts,
//     m1 - m2 < Z sqrt(m1 + m2): then it is ambiguous (RelocationResult::ambiguous) and the rival
//     is among its solutions. A look-alike place is not resolved by searching more (the whole
//     tree finds the same two), so ambiguity is reported, not searched;
//   - where even the whole tree's best explains less than search_below, a rival search
//     (Relocator::TreeOptions::rival) looks for a place elsewhere that close, which the tree,
//     bounded by its best, never keeps: on the real Infinite Corridor (20 frames, stride 40)
//     14 of the 49 windows named one place more than 1 m or 10 deg off without it, none with it.
// A single frame is relocated by the search directly.
#include <span>

#include "local_mapping/config.h"
#include "maps/feature_map.h"
#include "relocation/align.h"
#include "relocation/relocate.h"

namespace echoloc {

struct SegmentConfig {
  LocalMapConfig local_map;  // beta and max_range are taken from the relocation config
  AlignConfig align = default_align();
  // false: segments go straight to the interpretation tree over all returns (slower; the
  // local map is not used). CLI: --segment-method.
  bool use_local_map = true;
  // The share of the segment's returns a right pose is expected to explain, below which (with
  // confidence) the whole tree is searched: on real sonar right poses explain 50-80 % (clutter,
  // unmapped structure), wrong ones up to 63 % of a few dozen returns. 0: never. CLI: --search-below.
  double search_below = 0.5;
  // Z, the confidence of both acceptance tests in standard deviations (binomial share; difference
  // of two match counts). On the real Intel log (W=10) wrong places explaining 51-63 % of 46-77
  // returns ended four windows that the whole tree gets right with Z = 0 (26 -> 30/46).
  // CLI: --search-margin-sigmas.
  double search_margin_sigmas = 2.0;
  // An aligned pose's heading is trusted to this much when its returns are matched (radians;
  // the alignment's angle tolerance).
  double heading_tolerance = 5.0 * LocalMapConfig::kDeg;

  // Alignment of sonar local maps: point features may be corners or edges (one sonar cannot
  // tell them apart), three matched features suffice to propose a pose (the returns decide),
  // up to 16 hypotheses are verified, and the pairs of local features are bounded by the
  // pigeonhole rule with 2 spares (the returns verify the poses): on the simulated drives that
  // cut building1's instructions at 40 frames by 27 % and the corridor's by 27 %, with every
  // window's top-1 rank the same there and on real CSAIL and Intel sonar.
  static AlignConfig default_align() {
    AlignConfig a;
    a.corner_matches_edge = true;
    a.min_matches = 3;
    a.max_solutions = 16;
    a.max_pair_distance = 12.0;
    a.spare_features = 2;
    return a;
  }
};

class SegmentRelocator {
 public:
  // Throws ConfigError for invalid configs, InputError for an empty or degenerate map.
  SegmentRelocator(const FeatureMap& map, const RelocationConfig& config, const SegmentConfig& segment = {});

  RelocationResult relocate(std::span<const Observation> observations) const;
  // The same sources and acceptance test without the rival search: candidate places for a
  // caller that weighs them itself (the tracker carries each as a hypothesis and decides by
  // later frames), where ambiguity is only reported among the poses the sources verified.
  RelocationResult hypotheses(std::span<const Observation> observations) const;
  const Relocator& relocator() const { return relocator_; }
  const SegmentConfig& config() const { return segment_; }

 private:
  RelocationResult relocate(std::span<const Observation> observations, bool search_rivals) const;

  Relocator relocator_;
  SegmentConfig segment_;
  Aligner aligner_;
};

}  // namespace echoloc
