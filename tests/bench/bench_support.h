#pragma once
// What the benchmarks share: simulated scans at seeded free poses, per-iteration timings
// reported as median and p95 counters, and heap accounting for memory counters (the benchmark
// binary replaces the global operator new and delete, heap.cc, and counts live heap bytes).
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "data/observations.h"
#include "data/simulator.h"
#include "data/sonar_log.h"
#include "geometry/scene.h"
#include "maps/feature_map.h"

namespace echoloc::bench {

// `count` scans of `ring` at poses from `draw`, as observations (sensor poses = mounting poses).
std::vector<std::vector<Observation>> simulate_scans(const Scene& scene, const std::vector<Pose2>& ring,
                                                     const std::function<Pose2(std::mt19937_64&)>& draw, int count,
                                                     std::mt19937_64& rng, const SimulatorConfig& sim = {});

// Wall-clock and process CPU times of the iterations, reported as median_ms and p95_ms (wall)
// and median_cpu_ms and p95_cpu_ms (CPU of every thread: the figure to trust on a loaded
// machine, where wall time also counts waiting for a core).
class Timings {
 public:
  using Clock = std::chrono::steady_clock;
  struct Start {
    Clock::time_point wall;
    std::clock_t cpu;
  };
  static Start now() { return {Clock::now(), std::clock()}; }
  void add(const Start& start) {
    ms_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start.wall).count());
    cpu_ms_.push_back(1000.0 * double(std::clock() - start.cpu) / CLOCKS_PER_SEC);
  }
  void report(benchmark::State& state) const;

 private:
  std::vector<double> ms_, cpu_ms_;
};

// CPU milliseconds of the process since `start`.
inline double cpu_ms_since(const Timings::Start& start) {
  return 1000.0 * double(std::clock() - start.cpu) / CLOCKS_PER_SEC;
}

// Live heap bytes, and the most seen since the last reset_heap_peak().
std::size_t heap_bytes();
std::size_t heap_peak();
void reset_heap_peak();
constexpr double kMiB = 1024.0 * 1024.0;

// Each iteration of `state` calls relocate on the next of `inputs` (in turn), timed: reports
// the Timings counters and peak_MiB, the most heap one call needed above what was live before.
template <typename Input, typename Relocate>
void time_each(benchmark::State& state, const std::vector<Input>& inputs, Relocate&& relocate) {
  Timings timings;
  std::size_t next = 0, peak = 0;
  for (auto _ : state) {
    const std::size_t live = heap_bytes();
    reset_heap_peak();
    const auto t0 = Timings::now();
    benchmark::DoNotOptimize(relocate(inputs[next++ % inputs.size()]));
    timings.add(t0);
    peak = std::max(peak, heap_peak() - live);
  }
  timings.report(state);
  state.counters["peak_MiB"] = peak / kMiB;
}

// A shipped environment's map and drive (maps/environments, data/datasets), read once.
struct Drive {
  FeatureMap map;
  SonarLog log;
};
const Drive& shipped_drive(const std::string& env);

}  // namespace echoloc::bench
