// Map-vs-map alignment at building scale (relocation/align.h with pair_features, as `echoloc
// align` runs it for local maps over 100 features; issue 29 target: two whole-building maps align
// completely in <= 10 s). The shipped Intel laser map (860 features) against three maps of the
// same building: a copy moved and scaled by 1 % (as a grid at a wrong resolution), a copy moved
// with 10 % of its features dropped, and the map extracted from the Intel lab's real SLAM grid
// (maps/real/intel_grid.json, rescaled by the resolution the data give). Counters: complete (1:
// the search ran to its end), matches (of the best solution), features (of the other map).
//
//   build/bin/echoloc_bench --benchmark_filter=Align
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "maps/feature_map.h"
#include "relocation/align.h"

namespace echoloc {
namespace {

const std::string kRoot = ECHOLOC_SOURCE_DIR;

const FeatureMap& laser_map() {
  static const FeatureMap map = read_map(kRoot + "/maps/real/intel_real.json");
  return map;
}

FeatureMap dropped(FeatureMap map, double share, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::erase_if(map.features, [&](const Feature&) { return u(rng) < share; });
  return map;
}

void align_maps(benchmark::State& state, const FeatureMap& other) {
  AlignConfig c;
  c.pair_features = 30;
  RelocationResult r;
  for (auto _ : state) {
    r = align(laser_map(), other, c);
    benchmark::DoNotOptimize(r);
  }
  state.counters["complete"] = r.complete ? 1.0 : 0.0;
  state.counters["matches"] = r.solutions.empty() ? 0.0 : double(r.solutions.front().matches);
  state.counters["features"] = double(other.features.size());
}

void BM_Align_MovedAndScaledCopy(benchmark::State& state) {
  align_maps(state, moved(laser_map(), Pose2{3.0, -2.0, 0.4}, 1.01));
}
void BM_Align_MovedCopyTenthDropped(benchmark::State& state) {
  align_maps(state, dropped(moved(laser_map(), Pose2{-5.0, 4.0, -1.2}), 0.1, 5));
}
void BM_Align_RealSlamGrid(benchmark::State& state) {
  align_maps(state, moved(read_map(kRoot + "/maps/real/intel_grid.json"), Pose2{}, 0.05048451974123308 / 0.05));
}

BENCHMARK(BM_Align_MovedAndScaledCopy)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Align_MovedCopyTenthDropped)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Align_RealSlamGrid)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace echoloc
