#include "baselines/mcl/cluster.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

namespace echoloc {
namespace {

using Cell = std::tuple<int, int, int>;  // x, y, heading bin

}  // namespace

std::vector<Solution> particle_clusters(const MclMap& map, std::span<const Pose2> particles,
                                        std::span<const double> weights, std::span<const Pose2> sensors,
                                        std::span<const std::optional<double>> ranges, const MclConfig& c,
                                        std::mt19937_64& rng) {
  const int count = static_cast<int>(particles.size());
  const int heading_bins = std::max(1, static_cast<int>(std::round(2.0 * std::numbers::pi / c.cluster_theta)));
  std::map<Cell, std::vector<int>> cells;  // ordered: deterministic
  for (int i : low_variance_sample(weights, count, rng)) {
    const Pose2& p = particles[i];
    const int h = std::min(heading_bins - 1,
                           static_cast<int>((p.theta + std::numbers::pi) / (2.0 * std::numbers::pi) * heading_bins));
    cells[{static_cast<int>(std::floor(p.x / c.cluster_xy)), static_cast<int>(std::floor(p.y / c.cluster_xy)), h}]
        .push_back(i);
  }
  std::vector<Solution> out;
  std::map<Cell, bool> seen;
  for (const auto& [start, unused] : cells) {
    if (seen[start]) continue;
    // Flood fill over occupied neighbours.
    std::vector<Cell> todo{start};
    seen[start] = true;
    double sx = 0, sy = 0, sc = 0, ss = 0;
    int n = 0;
    while (!todo.empty()) {
      const auto [x, y, h] = todo.back();
      todo.pop_back();
      for (int i : cells.at({x, y, h})) {
        sx += particles[i].x;
        sy += particles[i].y;
        sc += std::cos(particles[i].theta);
        ss += std::sin(particles[i].theta);
        ++n;
      }
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dh = -1; dh <= 1; ++dh) {
            const Cell next{x + dx, y + dy, (h + dh + heading_bins) % heading_bins};
            if (cells.count(next) && !seen[next]) {
              seen[next] = true;
              todo.push_back(next);
            }
          }
    }
    if (n < c.min_cluster_weight * count) continue;
    Solution s;
    s.pose = {sx / n, sy / n, std::atan2(ss, sc)};
    s.cluster_size = n;
    double sq = 0.0;
    for (std::size_t i = 0; i < sensors.size(); ++i) {
      const std::optional<double> expected = map.expected_range(s.pose.compose(sensors[i]));
      if (!ranges[i] || !expected || std::abs(*ranges[i] - *expected) > c.match_tolerance) continue;
      ++s.matches;
      sq += (*ranges[i] - *expected) * (*ranges[i] - *expected);
    }
    s.rms = s.matches ? std::sqrt(sq / s.matches) : 0.0;
    out.push_back(s);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Solution& a, const Solution& b) { return a.cluster_size > b.cluster_size; });
  if (static_cast<int>(out.size()) > c.max_solutions) out.resize(c.max_solutions);
  return out;
}

}  // namespace echoloc
