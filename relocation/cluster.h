#pragma once
// Step 5 of Algorithm 1: clustering of computed locations within (x_e, y_e, theta_e) and
// ranking by number of matches, then residual.
#include <vector>

#include "relocation/config.h"
#include "relocation/solution.h"

namespace echoloc {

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
