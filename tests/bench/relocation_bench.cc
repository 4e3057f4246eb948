// Single-scan relocation speed (targets: median <= 10 ms in a 10 m room with pillars, <= 50 ms
// in a 60 m corridor of ~200 features, 24-sonar B21 ring, on a 2-core machine), and on every
// shipped environment. Each iteration relocates the next of 30 simulated scans; counters report
// the median and p95 per scan and the map's feature count.
//
//   build/bin/echoloc_bench --benchmark_min_time=3
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "data/rings.h"
#include "data/simulator.h"
#include "relocation/relocate.h"
#include "maps/environments.h"
#include "maps/free_space.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

// Draws 30 free poses in `map` and simulates a B21 scan at each.
template <class DrawPose>
void relocate_scans(benchmark::State& state, const FeatureMap& map, DrawPose draw) {
  const Scene s = make_scene(map);
  const Relocator relocator(s, RelocationConfig{});
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(2024);
  std::vector<std::vector<Observation>> scans;
  for (int k = 0; k < 30; ++k) {
    const auto ranges = simulate_scan(s, ring, draw(rng), SimulatorConfig{}, rng);
    std::vector<Observation> obs;
    for (std::size_t i = 0; i < ring.size(); ++i)
      if (ranges[i]) obs.push_back({ring[i], *ranges[i], 0, static_cast<int>(i), 0.0});
    scans.push_back(std::move(obs));
  }
  std::vector<double> ms;
  std::size_t next = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(relocator.relocate(scans[next++ % scans.size()]));
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p95_ms"] = ms[std::min(ms.size() - 1, ms.size() * 95 / 100)];
  state.counters["features"] = static_cast<double>(map.features.size());
}

void scene_scans(benchmark::State& state, const testing::TestScene& scene) {
  relocate_scans(state, scene.map, [&](std::mt19937_64& rng) { return testing::random_pose(scene, rng); });
}

void environment_scans(benchmark::State& state, const std::string& name) {
  const FeatureMap map = make_environment(name).map;
  relocate_scans(state, map, [&](std::mt19937_64& rng) { return random_free_pose(map, rng); });
}

void BM_SingleScan_Gallery10m(benchmark::State& state) { scene_scans(state, testing::gallery()); }
void BM_SingleScan_Corridor60m(benchmark::State& state) { scene_scans(state, testing::corridor(60.0)); }

BENCHMARK(BM_SingleScan_Gallery10m)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SingleScan_Corridor60m)->Unit(benchmark::kMillisecond)->MinTime(2.0);
// The shipped environments (maps/environments/).
BENCHMARK_CAPTURE(environment_scans, box, std::string("box"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, museum, std::string("museum"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, building1, std::string("building1"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, building5, std::string("building5"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, lobby7, std::string("lobby7"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, infinite_corridor, std::string("infinite_corridor"))->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
}  // namespace echoloc

BENCHMARK_MAIN();
