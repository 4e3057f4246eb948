// How single-scan relocation's cost grows with the map and with the scan: synthetic corridors
// (tests/support corridor: irregular door recesses, ~3.3 features per metre) and grids of rooms
// (room_grid: seeded door positions, ~24 features per room) from ~50 to ~5000 features, and
// rings of 8 to 48 sonars (uniform_ring, radius 0.26 m) in the 60 m corridor and the gallery.
// 12 scans per map (ideal sonar, seeded free poses); counters as relocation_bench's.
// scripts/bench.sh turns the JSON output into docs/scaling.svg (cost against features, log-log).
//
//   build/bin/echoloc_bench --benchmark_filter=Scaling
#include <random>

#include <benchmark/benchmark.h>

#include "bench_support.h"
#include "data/rings.h"
#include "relocation/relocate.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

void relocate(benchmark::State& state, const testing::TestScene& scene, const std::vector<Pose2>& ring) {
  const Scene s = make_scene(scene.map);
  const std::size_t before = bench::heap_bytes();
  const auto built = bench::Timings::now();
  const Relocator relocator(s, RelocationConfig{});
  relocator.build_index();
  state.counters["build_cpu_ms"] = bench::cpu_ms_since(built);
  state.counters["index_MiB"] = (double(bench::heap_bytes()) - double(before)) / bench::kMiB;
  std::mt19937_64 rng(99);
  const auto scans = bench::simulate_scans(
      s, ring, [&](std::mt19937_64& r) { return testing::random_pose(scene, r); }, 12, rng);
  bench::time_each(state, scans, [&](const auto& obs) { return relocator.relocate(obs); });
  state.counters["features"] = static_cast<double>(scene.map.features.size());
  state.counters["sonars"] = static_cast<double>(ring.size());
  double returns = 0;
  for (const auto& scan : scans) returns += double(scan.size()) / scans.size();
  state.counters["returns"] = returns;
}

// Corridor length for about `features` features (3.3 per metre).
void BM_Scaling_Corridor(benchmark::State& state) {
  relocate(state, testing::corridor(std::max(8.0, state.range(0) / 3.3)), ring_b21());
}
// An n x n grid of rooms (n = range(0)).
void BM_Scaling_RoomGrid(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  relocate(state, testing::room_grid(n, n), ring_b21());
}
void BM_Scaling_ReturnsCorridor60m(benchmark::State& state) {
  relocate(state, testing::corridor(60.0), uniform_ring(static_cast<int>(state.range(0)), 0.26));
}
void BM_Scaling_ReturnsGallery(benchmark::State& state) {
  relocate(state, testing::gallery(), uniform_ring(static_cast<int>(state.range(0)), 0.26));
}

BENCHMARK(BM_Scaling_Corridor)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(5000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(12);
BENCHMARK(BM_Scaling_RoomGrid)
    ->DenseRange(2, 4)
    ->Arg(6)
    ->Arg(9)
    ->Arg(12)
    ->Arg(15)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(12);
BENCHMARK(BM_Scaling_ReturnsCorridor60m)
    ->Arg(8)
    ->Arg(16)
    ->Arg(24)
    ->Arg(32)
    ->Arg(48)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(12);
BENCHMARK(BM_Scaling_ReturnsGallery)
    ->Arg(8)
    ->Arg(16)
    ->Arg(24)
    ->Arg(32)
    ->Arg(48)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(12);

}  // namespace
}  // namespace echoloc
