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
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include "bench_support.h"
#include "data/observations.h"
#include "data/rings.h"
#include "data/trajectory.h"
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

}  // namespace
}  // namespace echoloc
