#pragma once
// Step 5 of Algorithm 1: clustering of computed locations within (x_e, y_e, theta_e) and
// ranking by number of matches, then residual.
#include <vector>

#include "relocation/config.h"
#include "relocation/solution.h"

namespace echoloc {

// The running solution set of Algorithm 1 with its pruning by N and Delta (lines 38-48):
// a solution with K >= N is kept; when K - Delta > N, N rises to K - Delta and solutions with
// fewer matches are dropped. Shared by relocation and map-vs-map alignment.
class SolutionSet {
 public:
  SolutionSet(int min_matches, int delta) : n_(min_matches), delta_(delta) {}
  int needed() const { return n_; }  // the current N
  bool empty() const { return solutions_.empty(); }
  void add(Solution s);
  std::vector<Solution> take() { return std::move(solutions_); }

 private:
  int n_, delta_;
  std::vector<Solution> solutions_;
};

// Best first: more matches, then smaller rms (then position, for a deterministic order).
bool better(const Solution& a, const Solution& b);

// The clustering tolerances (x_e, y_e, theta_e) and how many clusters to keep (0: all).
struct ClusterTolerances {
  double x = 0.10, y = 0.10, theta = 10.0 * RelocationConfig::kDeg;
  int max_solutions = 0;
};

// Greedy in rank order: a solution within the tolerances of a cluster's best member joins it.
// Each cluster is reported at the mean pose of its members with the best member's match count,
// residual and assignment (members with fewer matches do not move the mean). Shared by
// relocation and map-vs-map alignment.
std::vector<Solution> cluster_and_rank(std::vector<Solution> solutions, const ClusterTolerances& tolerances);
std::vector<Solution> cluster_and_rank(std::vector<Solution> solutions, const RelocationConfig& config);

}  // namespace echoloc
