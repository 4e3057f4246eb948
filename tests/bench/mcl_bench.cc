// The Monte Carlo localization baseline (baselines/mcl/mcl.h): what its expected-range table costs
// per map (build_ms, table_MiB), and how fast the filter runs: each iteration is MCL over a
// 10-frame window of the shipped drive with `particles` particles (default MclConfig otherwise);
// items_per_second is particle updates (one motion sample and one 24-sonar weighting) per second.
//
//   build/bin/echoloc_bench --benchmark_filter=Mcl
#include <map>

#include <benchmark/benchmark.h>

#include "baselines/mcl/mcl.h"
#include "bench_support.h"

namespace echoloc {
namespace {

using bench::Drive;
const Drive& shipped(const std::string& env) { return bench::shipped_drive(env); }

MclConfig config(const SonarLog& log, int particles) {
  MclConfig c;
  c.particles = particles;
  c.min_range = log.min_range;
  c.max_range = log.max_range;
  return c;
}

void BM_MclTable(benchmark::State& state, const std::string& env) {
  const Drive& d = shipped(env);
  std::size_t bytes = 0;
  for (auto _ : state) bytes = MclMap(d.map, config(d.log, 1).map_config()).table_bytes();
  state.counters["table_MiB"] = bytes / bench::kMiB;
  state.counters["features"] = static_cast<double>(d.map.features.size());
}

void BM_MclWindow(benchmark::State& state, const std::string& env) {
  const Drive& d = shipped(env);
  const MonteCarloLocalizer mcl(d.map, config(d.log, static_cast<int>(state.range(0))));
  const int frames = static_cast<int>(d.log.frames.size());
  long long updates = 0;
  int next = 0;
  for (auto _ : state) {
    const int last = 9 + (next++ * 37) % (frames - 9);
    const MclResult r = mcl.localize(d.log, last - 9, last);
    updates += r.particle_updates;
    benchmark::DoNotOptimize(r.result.solutions.data());
  }
  state.SetItemsProcessed(updates);
  state.counters["particles"] = static_cast<double>(state.range(0));
}

BENCHMARK_CAPTURE(BM_MclTable, museum, std::string("museum"))->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_MclTable, building1, std::string("building1"))->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_MclTable, infinite_corridor, std::string("infinite_corridor"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_MclWindow, museum, std::string("museum"))
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_MclWindow, building1, std::string("building1"))
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_MclWindow, infinite_corridor, std::string("infinite_corridor"))
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace echoloc
