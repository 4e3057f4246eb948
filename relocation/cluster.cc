#include "relocation/cluster.h"

#include <algorithm>
#include <cmath>

namespace echoloc {

void SolutionSet::add(Solution s) {
  const int k = s.matches;
  if (k < n_) return;
  solutions_.push_back(std::move(s));
  if (k - delta_ > n_) {  // prune(x, K - Delta); N <- K - Delta
    n_ = k - delta_;
    std::erase_if(solutions_, [&](const Solution& x) { return x.matches < n_; });
  }
}

bool better(const Solution& a, const Solution& b) {
  if (a.matches != b.matches) return a.matches > b.matches;
  if (a.rms != b.rms) return a.rms < b.rms;
  if (a.pose.x != b.pose.x) return a.pose.x < b.pose.x;
  if (a.pose.y != b.pose.y) return a.pose.y < b.pose.y;
  return a.pose.theta < b.pose.theta;
}

std::vector<Solution> cluster_and_rank(std::vector<Solution> solutions, const RelocationConfig& config) {
  return cluster_and_rank(std::move(solutions), ClusterTolerances{config.cluster_xy, config.cluster_xy,
                                                                  config.cluster_theta, config.max_solutions});
}

std::vector<Solution> cluster_and_rank(std::vector<Solution> solutions, const ClusterTolerances& config) {
  std::sort(solutions.begin(), solutions.end(), better);
  struct Cluster {
    Solution best;
    double sx = 0, sy = 0, sc = 0, ss = 0;  // sums over the members with best.matches
    int members = 0, counted = 0;
  };
  std::vector<Cluster> clusters;
  for (const Solution& s : solutions) {
    auto near = [&](const Cluster& c) {
      return std::abs(s.pose.x - c.best.pose.x) <= config.x && std::abs(s.pose.y - c.best.pose.y) <= config.y &&
             std::abs(wrap_angle(s.pose.theta - c.best.pose.theta)) <= config.theta;
    };
    auto it = std::find_if(clusters.begin(), clusters.end(), near);
    if (it == clusters.end()) it = clusters.insert(clusters.end(), Cluster{s});
    Cluster& c = *it;
    c.members += s.cluster_size;
    if (s.matches == c.best.matches) {
      c.sx += s.pose.x;
      c.sy += s.pose.y;
      c.sc += std::cos(s.pose.theta);
      c.ss += std::sin(s.pose.theta);
      ++c.counted;
    }
  }
  std::vector<Solution> out;
  for (const Cluster& c : clusters) {
    Solution s = c.best;
    s.pose = {c.sx / c.counted, c.sy / c.counted, std::atan2(c.ss, c.sc)};
    s.cluster_size = c.members;
    out.push_back(std::move(s));
  }
  std::sort(out.begin(), out.end(), better);
  if (config.max_solutions > 0 && static_cast<int>(out.size()) > config.max_solutions) out.resize(config.max_solutions);
  return out;
}

}  // namespace echoloc
