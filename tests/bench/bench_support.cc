#include "bench_support.h"

#include <algorithm>
#include <map>
#include <string>

namespace echoloc::bench {

std::vector<std::vector<Observation>> simulate_scans(const Scene& scene, const std::vector<Pose2>& ring,
                                                     const std::function<Pose2(std::mt19937_64&)>& draw, int count,
                                                     std::mt19937_64& rng, const SimulatorConfig& sim) {
  const Simulator simulator(scene, sim);
  std::vector<std::vector<Observation>> scans;
  for (int k = 0; k < count; ++k) {
    const auto ranges = simulator.scan(ring, draw(rng), rng);
    std::vector<Observation> obs;
    for (std::size_t i = 0; i < ring.size(); ++i)
      if (ranges[i]) obs.push_back({ring[i], *ranges[i], 0, static_cast<int>(i), 0.0});
    scans.push_back(std::move(obs));
  }
  return scans;
}

void Timings::report(benchmark::State& state) const {
  if (ms_.empty()) return;
  auto put = [&](std::vector<double> v, const std::string& name) {
    std::sort(v.begin(), v.end());
    state.counters["median_" + name] = v[v.size() / 2];
    state.counters["p95_" + name] = v[std::min(v.size() - 1, v.size() * 95 / 100)];
  };
  put(ms_, "ms");
  put(cpu_ms_, "cpu_ms");
}

const Drive& shipped_drive(const std::string& env) {
  static std::map<std::string, Drive> cache;
  auto it = cache.find(env);
  if (it == cache.end()) {
    const std::string root = ECHOLOC_SOURCE_DIR;
    it = cache
             .emplace(env, Drive{read_map(root + "/maps/environments/" + env + ".json"),
                                 read_log(root + "/data/datasets/" + env + "-drive.json")})
             .first;
  }
  return it->second;
}

}  // namespace echoloc::bench
