// The bounded search on adversarial inputs (issue 6): what the Relocator constructor's per-map
// indexes cost (time, and the process's peak memory after building them) and how far relocate()
// overshoots its deadline (300 ms) on 5000 random walls, 48 sonars, every range equal and a map
// of parallel walls. Peak memory is per process: run one benchmark at a time for it,
//   build/bin/echoloc_bench --benchmark_filter=Adversarial_Construct/random_walls
#include <algorithm>
#include <chrono>
#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include "data/rings.h"
#include "relocation/relocate.h"
#include "support/adversarial.h"

namespace echoloc {
namespace {

constexpr double kDeadlineMs = 300.0;

double max_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

FeatureMap adversarial_map(const std::string& name) {
  return name == "random_walls" ? testing::random_walls(5000) : testing::parallel_walls();
}

RelocationConfig bounded() {
  RelocationConfig c;
  c.deadline_ms = kDeadlineMs;
  return c;
}

void Adversarial_Construct(benchmark::State& state, const std::string& name) {
  const FeatureMap map = adversarial_map(name);
  for (auto _ : state) {
    const Relocator r(make_scene(map), bounded());
    r.build_index();  // in full: a search builds only what it reaches before its deadline
    benchmark::DoNotOptimize(r);
  }
  state.counters["features"] = static_cast<double>(map.features.size());
  state.counters["peak_rss_mb"] = max_rss_mb();
}

// Relocates one scan (`scan`: "random", 24 B21 returns drawn in 0.5..8 m; "simulated", a B21
// scan at a random pose; "equal", 48 returns of `range`) against `name`'s map: the largest overshoot of the deadline
// per call, and the share of calls cut short.
void Adversarial_Deadline(benchmark::State& state, const std::string& name, const std::string& scan, double range) {
  const FeatureMap map = adversarial_map(name);
  const Relocator relocator(make_scene(map), bounded());
  const std::vector<Observation> obs = scan == "random"      ? testing::random_ranges(ring_b21(), 0.5, 8.0, 1)
                                       : scan == "simulated" ? testing::simulated_scan(map, ring_b21(), 1)
                                                             : testing::equal_ranges(uniform_ring(48, 0.3), range);
  double worst = -kDeadlineMs;
  int incomplete = 0, calls = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const RelocationResult r = relocator.relocate(obs);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    worst = std::max(worst, ms - kDeadlineMs);
    incomplete += !r.complete;
    ++calls;
  }
  state.counters["returns"] = static_cast<double>(obs.size());
  state.counters["overshoot_ms"] = worst;
  state.counters["incomplete"] = static_cast<double>(incomplete) / calls;
  state.counters["peak_rss_mb"] = max_rss_mb();
}

BENCHMARK_CAPTURE(Adversarial_Construct, random_walls, std::string("random_walls"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(Adversarial_Construct, parallel_walls, std::string("parallel_walls"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(Adversarial_Deadline, random_walls_b21_random, std::string("random_walls"), std::string("random"),
                  0.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(Adversarial_Deadline, random_walls_48_equal, std::string("random_walls"), std::string("equal"), 2.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(Adversarial_Deadline, parallel_walls_b21_simulated, std::string("parallel_walls"),
                  std::string("simulated"), 0.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(Adversarial_Deadline, parallel_walls_48_equal, std::string("parallel_walls"), std::string("equal"),
                  1.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace
}  // namespace echoloc
