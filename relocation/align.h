#pragma once
// Map-vs-map alignment: where a local feature map (in its own frame) lies in a global map.
//
// The hypothesize-and-test search of thesis Algorithm 1 (Cheng, ch. 3; Lim & Leonard, PAMI
// 2000), run over pairs of map features instead of pairs of sonar returns:
//
//   for each pair of local features (i, j):  // or of the first n - N + 2 + spares (spare_features)
//     pair_features(i, j)           // step 1: global pairs (p, q) passing binary constraints
//       generate_transforms(...)    //   0-2 rigid transforms per pairing
//       feasible(...)               // step 2: the pairing itself must match at its transform
//       Matcher::match(...)         // step 3: match all local features: K
//       refine_least_squares(...)   // step 4: least squares if K >= N, re-match; prune N, Delta
//   cluster_and_rank(...)           // step 5: clusters within (x_e, y_e, theta_e), sorted
//
// Transform generation (a local pair i, j paired with a global pair p, q of compatible types):
// - point + point (corners, edges, cylinder centres): the distances |ij| and |pq| must agree
//   within 2 x position_tolerance; one transform, the rotation of ij onto pq about their
//   midpoints. Pairs closer than 2 x position_tolerance fix no rotation and are skipped.
// - plane + plane: the angles from the first plane's direction to the second's must agree
//   modulo pi within 2 x angle_tolerance; planes crossing at less than min_crossing_angle are
//   skipped (parallel planes leave the translation along them free). Up to two transforms,
//   one per sign of the unoriented line direction: the rotation averaged over both planes, and
//   the intersection of the infinite lines carried onto the global intersection.
// - point + plane: not a one-parameter family here, because both features are matched to
//   features (not a range to a feature): the plane's line fixes the rotation up to the sign of
//   its direction and the point fixes the translation. The point-to-line distances must agree
//   within 2 x position_tolerance; a sign is kept only if the signed distance agrees too (both
//   are kept when the point lies on the line).
// Binary constraints also use the segments: a local plane is taken to be a piece of its
// global plane (a local map sees parts of walls), so a global segment must contain the local
// one, within 2 x position_tolerance, at the positions along the line implied by the pairing
// (measured from the lines' intersection, or from the point's foot). Matching (below) asks only
// for overlap, so such a plane is still matched, it just does not seed hypotheses.
//
// Spatial acceleration: the global map keeps tables of its feature pairs within the reach of
// the local map (its diameter, at most max_pair_distance, + 2 x position_tolerance), one table
// per pair of types, sorted by the pair's invariant (point-point distance, point-to-line
// distance, or how far the lines' intersection lies beyond the first segment). Each local pair
// binary-searches the window its constraint allows, so the pairs scanned are those of similar
// geometry, not n^2; the tables are built through a uniform grid. A second use of the grid:
// every feature is stored in each cell within position_tolerance of it, so matching a point is
// one cell lookup; and a bitmap of cells a third of the tolerance wide marks where a global
// point lies within it, so a local point that misses (most, at a wrong pose) is one bit read.
//
// A local feature matches a global one at a pose when the types are compatible (corner-corner,
// edge-edge, cylinder-cylinder with similar radii, plane-plane) and: points within
// position_tolerance; planes with directions within angle_tolerance (modulo pi), the local
// segment's midpoint within position_tolerance of the global line and the two segments
// overlapping along it (the global one widened by the tolerance). The nearest candidates are
// assigned first and each global feature is used at most once. Matching stops early once fewer
// than N local features can still match (exact: such a hypothesis could not be kept).
//
// Refinement minimises point-to-point distances and the distances of both endpoints of each
// local plane to its global line (Huber loss), then re-matches at the refined pose (up to three
// rounds, until the assignment is stable). The count after re-matching is the solution's K and
// the one that prunes: solutions with K < N are dropped, and when K - Delta > N the set is
// pruned to K - Delta matches and N raised to it. Two shortcuts avoid repeating a refinement
// without changing its outcome: a hypothesis whose step-3 assignment was already refined reuses
// that refinement, and one that moves no local feature more than position_tolerance / 2 from an
// already refined pose takes that pose's outcome (its matches there would be the same). Both
// still count in the solution's cluster_size.
#include <chrono>
#include <memory>

#include "maps/feature_map.h"
#include "relocation/solution.h"

namespace echoloc {

struct AlignConfig {
  // Points match within this distance (metres); a plane's midpoint must lie this close to the
  // global line. Binary constraints on pairs allow 2x (both features carry error). > 0.
  double position_tolerance = 0.15;
  // Plane directions match within this angle, modulo pi (radians; pairs of planes: 2x).
  // Default 5 deg. In (0, pi/2).
  double angle_tolerance = 5.0 * 0.017453292519943295;
  // Cylinders match only cylinders whose radii differ by at most this (metres). >= 0.
  double radius_tolerance = 0.10;
  // Whether a corner may match an edge (local maps built from sonar can confuse the weak
  // convex return with the strong concave one). Default false: types must agree.
  bool corner_matches_edge = false;
  // Two planes generate a transform only if their lines cross at least at this angle (radians;
  // default 15 deg): nearer to parallel, the intersection point is ill-conditioned. (0, pi/2].
  double min_crossing_angle = 15.0 * 0.017453292519943295;
  // Local pairs farther apart than this (metres) generate no hypotheses (every feature is still
  // matched). Well-separated pairs fix the pose best, and this bounds the global pair tables
  // when a large map is aligned with another. > 0.
  double max_pair_distance = 20.0;
  // N of Algorithm 1: the initial minimum number of matched local features (the pair itself
  // counts, so 2 accepts every feasible pairing). >= 2.
  int min_matches = 4;
  // Delta of Algorithm 1: solutions within Delta matches of the best are kept. >= 0.
  int delta = 0;
  // Step 5 clustering tolerances (metres, metres, radians). Refinements of one alignment agree
  // to noise level (centimetres, a fraction of a degree); at the 8 m radius of a typical local
  // map, 3 deg moves the far features by ~0.4 m, beyond 2 x position_tolerance, so poses further
  // apart are genuinely different alignments. >= 0.
  double cluster_x = 0.10;
  double cluster_y = 0.10;
  double cluster_theta = 3.0 * 0.017453292519943295;
  // At most this many solutions are returned, best first. >= 1.
  int max_solutions = 10;
  // Huber loss scale of the refinement (metres): residuals beyond it count linearly, so one
  // wrong match pulls the pose less. 0 means plain least squares. >= 0.
  double loss_scale = 0.05;
  // Wall-clock budget of the call in milliseconds; the search stops between local pairs once
  // it is spent and the result is marked incomplete. 0 means no deadline. >= 0.
  double deadline_ms = 0.0;
  // Which pairs of local features generate hypotheses. -1: every pair (exhaustive). >= 0:
  // Algorithm 1's pigeonhole bound (lines 45-48) instead: a solution matches at least N of the
  // n local features, so any n - N + 2 of them hold two of its own; pairs are taken among the
  // first n - N + 2 + spare_features features (in the local map's order: a sonar local map's
  // best-supported first), the bound shrinking as N rises. The spares stand in for matched
  // pairs that generate nothing (too close, near-parallel planes, beyond max_pair_distance), so
  // the search is no longer exhaustive: a hypothesis generator for a caller that verifies its
  // poses another way (a segment's returns). >= -1.
  int spare_features = -1;
  // Building-scale maps (hundreds of features each): 0, the default, lets every local feature
  // generate hypotheses (as above). M > 0: only pairs among the M most distinctive local features
  // do, ranked cylinders, then corners (concave junctions, few and well placed), then planes
  // longest first, then edges (many are where a wall stopped being seen); every local feature is
  // still matched and refined at each hypothesis. Not exhaustive: a solution none of whose
  // matched pairs lies among those M is missed; for two maps of one building sharing hundreds
  // of features it costs M^2 / 2 pairs instead of n^2 / 2 (docs/grids.md). >= 0.
  int pair_features = 0;
};

// Throws ConfigError naming the first field outside its domain.
void validate(const AlignConfig& config);

// Solutions are poses of the local map's origin in the global frame, best first (most matches,
// then smallest rms). assignment: Match{observation = local feature index, target = global
// feature index, residual = distance in metres (planes: rms of both endpoints' distances to the
// global line)}, sorted by local index; rms is over those residuals. Throws ConfigError for an
// invalid config and InputError if either map is empty. Thread-safe; never prints.
RelocationResult align(const FeatureMap& global, const FeatureMap& local, const AlignConfig& config = {});

namespace alignment {
class GlobalIndex;
}

// The global map indexed once (pair tables up to max_pair_distance), for aligning many local
// maps: the same search as align(), without rebuilding the index per call. Thread-safe.
class Aligner {
 public:
  // Throws ConfigError for an invalid config and InputError for an empty or degenerate map.
  Aligner(const FeatureMap& global, const AlignConfig& config = {});
  ~Aligner();
  Aligner(Aligner&&) noexcept;

  // As align(global, local, config), stopping at `until` too (a caller's own deadline, e.g. one
  // segment's) if that comes before config().deadline_ms. Throws InputError for an empty or
  // degenerate local map.
  RelocationResult align(const FeatureMap& local, std::chrono::steady_clock::time_point until =
                                                      std::chrono::steady_clock::time_point::max()) const;
  const AlignConfig& config() const { return config_; }

 private:
  AlignConfig config_;
  std::unique_ptr<const alignment::GlobalIndex> index_;
};

}  // namespace echoloc
