#pragma once
// What the benchmarks share: simulated scans at seeded free poses, per-iteration timings
// reported as median and p95 counters, and heap accounting for memory counters (the benchmark
// binary replaces the global operator new and delete, heap.cc, and counts live heap bytes).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>
#include <functional>
#include <random>
#include <vector>

#include "data/observations.h"
#include "data/simulator.h"
#include "geometry/scene.h"

namespace echoloc::bench {

// `count` scans of `ring` at poses from `draw`, as observations (sensor poses = mounting poses).
std::vector<std::vector<Observation>> simulate_scans(const Scene& scene, const std::vector<Pose2>& ring,
                                                     const std::function<Pose2(std::mt19937_64&)>& draw, int count,
                                                     std::mt19937_64& rng, const SimulatorConfig& sim = {});

// Times of the iterations, reported as median_ms and p95_ms.
class Timings {
 public:
  using Clock = std::chrono::steady_clock;
  void add(Clock::time_point start) { ms_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count()); }
  void report(benchmark::State& state) const;

 private:
  std::vector<double> ms_;
};

// Live heap bytes, and the most seen since the last reset_heap_peak().
std::size_t heap_bytes();
std::size_t heap_peak();
void reset_heap_peak();
constexpr double kMiB = 1024.0 * 1024.0;

}  // namespace echoloc::bench
