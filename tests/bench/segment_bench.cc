// Segment relocation speed (pipeline/segment_relocation.h: local map, alignment, the last scan's
// search, verification with every return): windows of 1, 5, 10, 20 and 40 frames carried together by odometry
// (issue 7 target: a 40-frame segment in a 240 m corridor <= 500 ms), on the shipped drives of
// the corridor environments (data/datasets/<env>-drive.json: realistic sonar, people, drifting
// odometry) and on a drive down a simulated 240 m corridor (tests/support corridor, ~800
// features, same sonar). Each iteration relocates the next of 8 segments spread evenly along
// the drive; counters: median and p95 wall and CPU ms (as relocation_bench), returns (mean
// observations per segment), peak_MiB.
//
//   build/bin/echoloc_bench --benchmark_filter=Segment
#include <algorithm>
#include <map>
#include <random>

#include <benchmark/benchmark.h>

#include "bench_support.h"
#include "data/observations.h"
#include "data/rings.h"
#include "data/trajectory.h"
#include "local_mapping/local_map.h"
#include "maps/environments.h"
#include "pipeline/segment_relocation.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

using bench::Drive;
const Drive& shipped(const std::string& env) { return bench::shipped_drive(env); }

// A drive along the middle of a 240 m corridor, as scripts/make-datasets.sh simulates the
// shipped ones (realistic sonar, default odometry drift; no people).
const Drive& corridor240() {
  static const Drive drive = [] {
    Drive d{testing::corridor(240.0).map, {}};
    const std::vector<Eigen::Vector2d> path{{1.0, 1.1}, {239.0, 1.1}};
    std::mt19937_64 rng(12);
    d.log = simulate_trajectory(make_scene(d.map), ring_b21(), drive_path(path), SimulatorConfig::realistic(),
                                OdometryConfig{}, rng);
    return d;
  }();
  return drive;
}

void segments(benchmark::State& state, const Drive& drive) {
  const int window = static_cast<int>(state.range(0)), frames = static_cast<int>(drive.log.frames.size());
  RelocationConfig config;
  config.min_range = drive.log.min_range;
  config.max_range = drive.log.max_range;
  const SegmentRelocator relocator(drive.map, config);  // local map + alignment + verification
  std::vector<std::vector<Observation>> segs;
  double returns = 0;
  for (int k = 0; k < 8; ++k) {
    const int last = window - 1 + k * (frames - window) / 7;
    segs.push_back(observations(drive.log, last - window + 1, last));
    returns += segs.back().size() / 8.0;
  }
  bench::time_each(state, segs, [&](const auto& obs) { return relocator.relocate(obs); });
  state.counters["window"] = window;
  state.counters["returns"] = returns;
  state.counters["features"] = static_cast<double>(drive.map.features.size());
}

// The first stage alone (local_mapping/: fusing a window's returns into features), whose vote
// grows fastest with the window: the same 8 segments.
void local_maps(benchmark::State& state, const Drive& drive) {
  const int window = static_cast<int>(state.range(0)), frames = static_cast<int>(drive.log.frames.size());
  LocalMapConfig config;
  config.max_range = std::min(config.max_range, drive.log.max_range);
  std::vector<std::vector<Observation>> segs;
  double features = 0;
  for (int k = 0; k < 8; ++k) {
    const int last = window - 1 + k * (frames - window) / 7;
    segs.push_back(observations(drive.log, last - window + 1, last));
    features += build_local_map(segs.back(), config).features.size() / 8.0;
  }
  bench::time_each(state, segs, [&](const auto& obs) { return build_local_map(obs, config); });
  state.counters["window"] = window;
  state.counters["local_features"] = features;
}

void BM_LocalMap_Building5(benchmark::State& state) { local_maps(state, shipped("building5")); }
void BM_LocalMap_InfiniteCorridor(benchmark::State& state) { local_maps(state, shipped("infinite_corridor")); }

void BM_Segment_Building1(benchmark::State& state) { segments(state, shipped("building1")); }
void BM_Segment_Building5(benchmark::State& state) { segments(state, shipped("building5")); }
void BM_Segment_InfiniteCorridor(benchmark::State& state) { segments(state, shipped("infinite_corridor")); }
void BM_Segment_Corridor240m(benchmark::State& state) { segments(state, corridor240()); }

#define ECHOLOC_WINDOWS ->Arg(1)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond)->Iterations(8)
BENCHMARK(BM_Segment_Building1) ECHOLOC_WINDOWS;
BENCHMARK(BM_Segment_Building5) ECHOLOC_WINDOWS;
BENCHMARK(BM_Segment_InfiniteCorridor) ECHOLOC_WINDOWS;
BENCHMARK(BM_Segment_Corridor240m) ECHOLOC_WINDOWS;
#undef ECHOLOC_WINDOWS
BENCHMARK(BM_LocalMap_Building5)->Arg(10)->Arg(40)->Unit(benchmark::kMillisecond)->Iterations(24);
BENCHMARK(BM_LocalMap_InfiniteCorridor)->Arg(10)->Arg(40)->Unit(benchmark::kMillisecond)->Iterations(24);

}  // namespace
}  // namespace echoloc
