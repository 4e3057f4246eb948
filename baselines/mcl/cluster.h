#pragma once
// The answer of Monte Carlo localization (baselines/mcl/mcl.h): the particle set's clusters as
// ranked solutions. The weighted set is resampled (low variance, Table 4.4) so every particle
// weighs the same, binned into (cluster_xy, cluster_xy, cluster_theta) cells, and connected
// occupied cells (the 26 neighbours, heading wrapping round) form one cluster, as AMCL's
// pf_cluster_stats does. Each cluster is reported at its mean pose (circular mean heading) with
// its share of the particles; clusters under min_cluster_weight are dropped, the heaviest
// max_solutions kept. A solution's `matches` are the returns of the last frame within
// match_tolerance of their expected range at that pose and `rms` their residual.
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "baselines/mcl/map.h"
#include "baselines/mcl/mcl.h"
#include "relocation/solution.h"

namespace echoloc {

std::vector<Solution> particle_clusters(const MclMap& map, std::span<const Pose2> particles,
                                        std::span<const double> weights, std::span<const Pose2> sensors,
                                        std::span<const std::optional<double>> ranges, const MclConfig& config,
                                        std::mt19937_64& rng);

}  // namespace echoloc
