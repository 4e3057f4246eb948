#pragma once
// Search-based relocation (Cheng, "Mobile Robot Relocation", ch. 3, Algorithm 1; after Lim and
// Leonard, IEEE PAMI 22(9), 2000): find the robot pose from sonar returns and a feature map
// with no prior, by hypothesize and test over an interpretation tree.
//
//   candidates = pairings of two returns with two targets      // step 1 + unary, binary constraints
//   poses      = generate_locations(candidates)                // 0-2 per pairing, trial heading
//   poses      = keep_feasible(poses)                          // step 2: Eq. 3.2, occlusion
//   scored     = match_remaining(poses)                        // step 3: Eq. 3.3
//   refined    = refine_least_squares(scored)                  // step 4: Ceres, prune N/Delta
//   solutions  = cluster_and_rank(refined)                     // step 5
//
// Returns are observations (data/observations.h): a range and the pose of its sensor in the
// robot frame at the time of the last frame. A single scan and a segment of frames carried
// together by odometry are searched by the same code; in a segment, the two returns of a
// generating pairing come from one frame and all observations are matched.
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "data/observations.h"
#include "geometry/scene.h"
#include "relocation/config.h"
#include "relocation/hypothesis.h"
#include "relocation/solution.h"

namespace echoloc {

// Holds a map's scene and per-map indexes (target faces, each face's neighbours sorted by
// distance). Build once, relocate many times; relocate() is const and thread-safe. A face's
// neighbour list is built the first time a search needs it and kept for later relocations, so
// building the index is part of the search the deadline bounds (a 5000-wall map costs seconds
// to index in full) and a map pays only for the places its scans could be.
class Relocator {
 public:
  // Throws ConfigError for an invalid config.
  Relocator(Scene scene, const RelocationConfig& config);

  RelocationResult relocate(std::span<const Observation> observations) const;

  using Clock = std::chrono::steady_clock;

  // What bounds one search besides the config.
  struct TreeOptions {
    // Poses found another way, verified first (as verify() does, headings trusted to
    // +-heading_tolerance): their solutions bound the tree from its first pairing, and the
    // result is still the exhaustive search's.
    std::span<const Pose2> seeds;
    double heading_tolerance = 0.0;
    // The search also stops here (a caller's own deadline, e.g. one segment's), whichever
    // comes first with config().deadline_ms.
    Clock::time_point until = Clock::time_point::max();
    // Replaces config().delta for this search (>= 0): a caller that uses the solutions as
    // hypotheses for more returns to decide keeps the near-best too.
    std::optional<int> delta;
    // 0: exhaustive (each frame's returns pair among its first m - N + 2, and spares). >= 2:
    // pairs among each frame's first `generators` returns only (spread around the ring), no
    // more than that bound: no longer exhaustive, a hypothesis generator for a caller that
    // verifies the poses with more returns. A pose is still found if two of its matched returns
    // are among those and fix it.
    int generators = 0;
    // What made each return, where a caller knows (a local map fused it into a wall, or into
    // a corner, edge or cylinder): step 1 pairs a return heard as a Plane with plane faces
    // only, one heard as a Point with the other faces only, one heard as Any with all. Empty:
    // Any for every return. A frame's returns heard as a Plane or a Point come first among its
    // generators (spread round the ring among themselves): their pairings are the fewest, and
    // a return a caller could not label is the likeliest clutter. A hypothesis generator: a
    // pose is found only from pairs of returns labelled rightly (or Any). Step 3 matches every
    // face as ever.
    enum class Heard : unsigned char { Any, Plane, Point };
    std::span<const Heard> heard;  // one per observation, or empty
    // A search for a rival of a found pose: solutions within `radius` metres and `heading`
    // radians of `pose` are not kept, nor any with fewer than `at_least` matches (which replaces
    // config().min_matches: a place may be close to a best of few matches with fewer than a
    // solution needs), and the search ends with the first pair of returns that yields one
    // (whether a rival exists is the question, not which is best). Exhaustive like the tree: no
    // solution means no place elsewhere explains `at_least` returns.
    struct Rival {
      Pose2 pose;
      double radius = 0.0, heading = 0.0;
      int at_least = 0;
    };
    std::optional<Rival> rival;
  };

  // The same search, bounded by `options` (ConfigError for a negative delta or generators
  // other than 0 or >= 2; InputError for `heard` neither empty nor one per observation).
  RelocationResult relocate(std::span<const Observation> observations, const TreeOptions& options) const;

  // Steps 3-5 only, from given trial poses (hypotheses found another way, e.g. by aligning a
  // local map): each pose's returns are matched, refined and re-matched, pruned by N/Delta,
  // clustered and ranked exactly as the search's own trial poses. Each pose's heading is
  // trusted to +-heading_tolerance (radians): matches must agree with a heading in that
  // interval (Eq. 3.2), as a search trial pose's must with its generating pair's.
  RelocationResult verify(std::span<const Observation> observations, std::span<const Pose2> poses,
                          double heading_tolerance) const;

  // What verify() found for each pose. A pose is matched and refined on its own, so its
  // solutions never change: a caller whose list of poses grows (a segment's stages) keeps them.
  struct Verified {
    std::vector<std::vector<Solution>> solutions;  // per pose, in pose order
  };
  // verify() of all `poses`, the first verified.solutions.size() of which an earlier call with
  // `verified` verified (the same observations and tolerance); `verified` gains the others,
  // and the result's stats count only their work. InputError if `verified` holds more poses.
  RelocationResult verify(std::span<const Observation> observations, std::span<const Pose2> poses,
                          double heading_tolerance, Verified& verified) const;

  // When a search started at `start` must stop: start + config().deadline_ms, or never.
  Clock::time_point deadline(Clock::time_point start) const;

  // Builds the whole pairing index now rather than as searches need it: for a long-lived
  // relocator that wants no first-search latency, and for measuring what the index costs.
  void build_index() const;

  const Scene& scene() const { return scene_; }
  const RelocationConfig& config() const { return config_; }

 private:
  struct Search;

  using Neighbours = std::vector<std::pair<float, int>>;  // float: half the memory

  // Face f's neighbours, built on first use (thread-safe), and the clearances of f and of
  // every face in the list with them: clearance_[f] and clearance_[g] may then be read directly.
  const Neighbours& neighbours(int f) const;
  // face_clearance(f) up to max_range + r_e, rounded up to a float, built on first use
  // (thread-safe).
  float clearance(int f) const;

  Scene scene_;
  RelocationConfig config_;
  std::vector<Face> faces_;
  std::vector<std::vector<int>> faces_of_;  // faces_of_[target]: that target's faces
  double reach_ = 0.0;                      // the farthest apart two targets of a pairing can be
  // neighbours_[f]: (distance between shapes, face) for faces within reach_, nearest first.
  mutable std::vector<Neighbours> neighbours_;
  mutable std::unique_ptr<std::once_flag[]> built_;
  mutable std::vector<float> clearance_;
  mutable std::unique_ptr<std::once_flag[]> cleared_;
};

}  // namespace echoloc
