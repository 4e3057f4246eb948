#pragma once
// Segment (multi-vantage) relocation: where the robot is at the last frame of a trajectory
// segment, from all the segment's returns carried into that frame by odometry.
//
//   local   = build_local_map(observations)              // local_mapping/: fuse returns into features
//   poses   = align(global map, local)                   // relocation/align.h: feature-pair search
//   result  = verify(observations, poses)                // steps 3-5 of Algorithm 1 over every return
//   while result explains too few returns, for up to scan_frames frames
//   (the last, then the fullest):
//     if the local map fused enough of the frame's returns (scan_by_kind):
//       poses += relocate(observations of that frame,    // returns paired only with faces of
//                         heard = what the local map     // the kind they were fused into
//                                 fused them into)
//       result = verify(observations, poses)
//       stop if result explains enough, or its best is the best before and found again
//     poses += relocate(observations of that frame,      // the interpretation tree, one scan,
//                       generators = scan_generators)    // from pairs of its first returns
//     result = verify(observations, poses)
//     stop if that frame's search found result's best pose too
//   while result explains too few returns to skip the whole tree (with confidence), and gains:
//     result = verify(observations, poses of result)     // refinement continued (converge_rounds)
//   if result explains too few returns to skip the whole tree (with confidence):
//     poses += relocate(observations of the last frame, // exhaustive, its near-best too
//                       delta = rescan_delta)
//     result = verify(observations, poses)
//   if result still explains too few returns:
//     result = relocate(observations, seeds = poses)     // the whole tree, bounded by the seeds
//
// The local map turns hundreds of returns into a few dozen features, and aligning features
// is far cheaper than pairing returns: most segments end after the first stage, in a few
// milliseconds. A single scan's search adds the hypotheses a poor local map misses (open
// spaces, few walls in range), and the whole tree those that neither finds (real sonar's
// sparse, cluttered returns). Each stage is paid for only when the one before explains less
// than a share of the returns (`scan_below`, `search_below`, the latter with a confidence
// margin: `search_margin_sigmas`). The returns of the whole segment decide between the
// hypotheses and refine them, so the reported pose, its match count and its ranking mean what
// they mean for a single scan. A single frame is relocated by the search directly.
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
  // local map is not used).
  bool use_local_map = true;
  // When the best aligned pose explains less than this share of the segment's returns (or
  // there is none), the interpretation tree over one frame's returns (a single scan) adds its
  // poses, verified with the aligned ones by all the segment's returns (see scan_frames). On
  // the simulated drives the truth explains 77-88 % of a 10-frame window and the wrong places
  // the local map proposes 50-69 %. 0: only when the aligned poses leave no solution at all.
  double scan_below = 0.75;
  // Frames whose own search (a single scan) may add poses that way, one at a time until the
  // best pose explains scan_below: the last frame, then the others with the most returns
  // first. 2 serves a simulated corridor window whose last frame alone fits a wrong place (the
  // whole tree, 11 s, otherwise), but on real CSAIL sonar a second frame's wrong pose
  // explaining half the returns kept the whole tree from finding the truth (15/20 -> 14/20 at
  // W=10), so the default is the last frame only.
  int scan_frames = 1;
  // A frame's search there pairs its first scan_generators returns only (spread around the
  // ring), not the m - N + 4 of the exhaustive search (15 of a 24-sonar scan whose best pose
  // explains 13): its poses are hypotheses that all the segment's returns verify, and a pose
  // is missed only if fewer than two of its matched returns are among those. Where the
  // verified poses still leave the whole tree looking needed, the last frame's exhaustive
  // search follows first (rescan_delta). On the simulated drives (W = 10-40) 6 cut the
  // instructions of building5 by 11-34 % and of the 250 m corridor by 3-39 %, with the same
  // top-1 successes there and on real CSAIL, Intel and Infinite Corridor sonar; with 4,
  // building5's at 10 frames rose 7-fold. 0: the exhaustive search.
  int scan_generators = 6;
  // A frame's search there is first run with each return paired only with faces of the kind
  // the local map fused it into (walls, or corners, edges and cylinders; returns fused into
  // neither, or into both, pair with all and come last among the generators), when at least
  // this share of the frame's returns were fused. Most of a frame search's pairings are point
  // with point (90 % in the simulated corridor), and a return a wall explains needs none of
  // them. That search ends stage 2 if the verified poses then explain scan_below, or if the
  // best pose before it is still the best and it found that pose too (two sources agreeing);
  // otherwise the frame's full search follows. Where the local map fused few of the frame's
  // returns (galleries, open space) the first search is mostly wasted, hence the share. With
  // 0.6, instructions on the simulated drives (W = 10, 20, 40) fell 33 %, -2 % and 3 % in the
  // 250 m corridor, 14 %, 20 % and 8 % in building5, and -2 %, 0 and 0 in building1, with every
  // window's top-1 rank the same there and on real CSAIL (W = 5, 10) and Intel (W = 10, 20)
  // sonar; gated instead by the share fused into walls (0.25), 29 %, -3 %, 3 %, 12 %, 20 %,
  // 5 %; run for every frame (0), the corridor at 20 frames cost 12 % more. Ending stage 2
  // whenever the first search found the best pose, without that agreement, lost the corridor's
  // window of frames 1600-1609 (0.59 of its returns explained, where the full search finds
  // 0.86). Above 1: never.
  double scan_by_kind = 0.6;
  // Before the whole tree, the last frame's exhaustive search, keeping every pose within this
  // many matches of its best (that search's Delta): a sparse frame's best pose is often a
  // look-alike place, and the segment's returns can pick the truth among its near-best. The
  // simulated corridor's window of frames 100-119 (8 returns in the last) found the truth among
  // the 79 poses of Delta = 1, and 6.8 s of whole tree became 0.2 s; on real CSAIL sonar
  // (W=10) three windows of 20 skipped the whole tree, the same 15 right (measured before
  // search_margin_sigmas). It runs only where the whole tree would (search_below), after a
  // frame's search (scan_frames, scan_below). 0, or not above the relocation config's delta: no
  // second search.
  int rescan_delta = 1;
  // Before the whole tree is judged needed (search_below), the verified solutions are
  // verified again from their refined poses, up to this many times while that gains their
  // best returns. Refinement re-matches refine_rounds times, and a pose whose heading is a
  // little off gains returns round by round as a segment's far vantage points come within r_e:
  // the simulated corridor's window of frames 700-739 ended its stages 2.8 deg off, explaining
  // 318 of its 630 returns, and the whole tree (36M pairings, 35 s) found the same place
  // explaining 491; verified once more, the stages' pose explains 482, and the window costs
  // 0.1 s. No other window of the simulated drives or of real CSAIL and Intel changed its top-1
  // success (W = 1-40; one real Intel window's error fell from 4.2 to 0.8 cm), and where it
  // gains nothing it costs one verification. 0: no second verification.
  int converge_rounds = 3;
  // An aligned pose's heading is trusted to this much when its returns are matched (radians;
  // the alignment's angle tolerance).
  double heading_tolerance = 5.0 * LocalMapConfig::kDeg;
  // When the best verified pose, the frames' searches' included, still explains less than
  // this share of the segment's returns (or there is none), the hypotheses are not trusted: the
  // interpretation tree searches every return, seeded with them (Relocator::relocate with
  // seeds). Real sonar (sparse, cluttered returns, few features fused) needs it;
  // well-explained segments never pay for it. 0: never.
  double search_below = 0.5;
  // ... and "explains" means with confidence: the share p of the n returns less this many
  // binomial standard deviations, sqrt(p (1 - p) / n), must reach search_below. A share of a
  // few dozen real returns is weak evidence: on the real Intel log (W=10, 46 windows) wrong
  // places explaining 51-63 % of 46-77 returns ended four windows that the whole tree gets
  // right (26 -> 30/46, 63 -> 72 s); CSAIL and the real Infinite Corridor keep their successes.
  // (A simulated corridor window, frames 700-739, whose stages' pose explained 51 % of its 630
  // returns then ran the whole tree, 35 s, until converge_rounds.) 0: the plain share.
  double search_margin_sigmas = 2.0;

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
  const Relocator& relocator() const { return relocator_; }
  const SegmentConfig& config() const { return segment_; }

 private:
  Relocator relocator_;
  SegmentConfig segment_;
  Aligner aligner_;
};

}  // namespace echoloc
