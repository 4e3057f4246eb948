// Single-scan relocation speed (issue 7 targets, median per scan with a 24-sonar B21 ring on the
// 2-core machine: <= 10 ms in a 10 m room with pillars, <= 50 ms in a 60 m corridor of ~200
// features, <= 200 ms in a 240 m corridor of ~800), on every shipped environment, and what a
// map's index costs to build and to hold. Each iteration relocates the next of 30 scans simulated
// at seeded free poses (the ideal sonar: README's table; realistic scans are in segment_bench).
// Counters: median and p95 per scan (wall: median_ms, p95_ms; CPU: median_cpu_ms, p95_cpu_ms),
// features, build_cpu_ms and index_MiB (the Relocator's construction: CPU time and the heap it
// keeps), peak_MiB (the most heap a relocation needed above what was live before it).
//
//   build/bin/echoloc_bench --benchmark_filter=SingleScan
#include <random>

#include <benchmark/benchmark.h>

#include "bench_support.h"
#include "data/rings.h"
#include "data/simulator.h"
#include "maps/environments.h"
#include "maps/free_space.h"
#include "relocation/relocate.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

using DrawPose = std::function<Pose2(std::mt19937_64&)>;

void relocate_scans(benchmark::State& state, const FeatureMap& map, const DrawPose& draw) {
  const Scene scene = make_scene(map);
  const std::size_t before = bench::heap_bytes();
  const auto built = bench::Timings::now();
  // The relocator is told the simulated sonar's model (one 30-degree cone, 1 cm noise: the
  // ideal simulator's); the default per-type model on these scans is a mismatch that costs
  // time (docs/sensor-model.md).
  RelocationConfig config;
  config.sensor = SimulatorConfig{}.sensor_model();
  const Relocator relocator(scene, config);
  relocator.build_index();
  const double build_ms = bench::cpu_ms_since(built);
  const double index_mib = (double(bench::heap_bytes()) - double(before)) / bench::kMiB;
  std::mt19937_64 rng(2024);
  const auto scans = bench::simulate_scans(scene, ring_b21(), draw, 30, rng);
  bench::time_each(state, scans, [&](const auto& obs) { return relocator.relocate(obs); });
  state.counters["features"] = static_cast<double>(map.features.size());
  state.counters["build_cpu_ms"] = build_ms;
  state.counters["index_MiB"] = index_mib;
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
void BM_SingleScan_Corridor240m(benchmark::State& state) { scene_scans(state, testing::corridor(240.0)); }

BENCHMARK(BM_SingleScan_Gallery10m)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SingleScan_Corridor60m)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SingleScan_Corridor240m)->Unit(benchmark::kMillisecond)->MinTime(2.0);
// The shipped environments (maps/environments/).
BENCHMARK_CAPTURE(environment_scans, box, std::string("box"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, museum, std::string("museum"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, building1, std::string("building1"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, building5, std::string("building5"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, lobby7, std::string("lobby7"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(environment_scans, infinite_corridor, std::string("infinite_corridor"))
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

}  // namespace
}  // namespace echoloc

BENCHMARK_MAIN();
