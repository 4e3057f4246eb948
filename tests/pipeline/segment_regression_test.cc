// Regression floors for segment (multi-vantage) relocation on the shipped drives
// (data/datasets/<env>-drive.json: realistic simulated sonar, drifting odometry, people):
// windows of 10 and 40 frames (1.5 and 6 m of travel at most), local map + alignment +
// verification with every return, and the later stages where that explains too little
// (pipeline/segment_relocation.h). Floors are the measured top-1 rates less a margin of about
// one segment in twenty.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "evaluation/evaluate.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"
#include "pipeline/segment_relocation.h"
#include "support/datasets.h"
#include "support/identical.h"

namespace echoloc {
namespace {

struct Floor {
  const char* env;
  int window;
  int stride;
  double top1;  // measured 2026-12-14, less the margin
};

class SegmentRegression : public ::testing::TestWithParam<Floor> {};

// The top-1 pose within the evaluation's tolerances of the truth: 0.10 m, 5 deg.
bool right(const RelocationResult& r, const Pose2& truth) {
  return !r.solutions.empty() && std::hypot(r.solutions[0].pose.x - truth.x, r.solutions[0].pose.y - truth.y) <= 0.10 &&
         std::abs(wrap_angle(r.solutions[0].pose.theta - truth.theta)) <= 5.0 * std::numbers::pi / 180.0;
}

// The thesis's sonar (one 50-degree cone, r_e = 0.10 m, bearings weighed over that cone): the
// windows below were chosen, before the per-type sensor model (docs/sensor-model.md), as
// places where a stage was needed; with the model most of them are right without it.
RelocationConfig thesis_sonar(RelocationConfig c) {
  c.sensor = SensorModel::single(50.0 * std::numbers::pi / 180.0);
  c.range_tolerance = 0.10;
  c.bearing_sigma = c.sensor.cone(TargetType::Plane) / std::sqrt(12.0);
  return c;
}

// The window of frames first..last of a shipped drive, relocated with `segment`.
RelocationResult relocate_window(const testing::Dataset& d, int first, int last, const SegmentConfig& segment) {
  return SegmentRelocator(d.map, d.config, segment).relocate(observations(d.log, first, last));
}

TEST_P(SegmentRegression, TopOneSuccessStaysAboveItsFloor) {
  const Floor f = GetParam();
  const testing::Dataset d = testing::shipped_dataset(f.env, "drive");
  const SonarLog& log = d.log;
  const SegmentRelocator relocator(d.map, d.config);
  EvaluationConfig ec;
  ec.window = f.window;
  ec.stride = f.stride;
  const EvaluationSummary s = summarize(evaluate(search_method(relocator, log), log, ec));
  ASSERT_GE(s.segments, 9);
  EXPECT_GE(double(s.top1) / s.segments, f.top1) << f.env << ": top-1 " << s.top1 << "/" << s.segments;
  EXPECT_LT(s.median_position_error, 0.05) << f.env;
  EXPECT_EQ(s.incomplete, 0);
}

// Measured (window 40): building1 18/18 and building5 19/19 at stride 20, infinite_corridor
// 41/41 at stride 40. Window 10: building5 16/16 at stride 25, infinite_corridor 17/17 at
// stride 100 (docs/segments.md).
INSTANTIATE_TEST_SUITE_P(Drives, SegmentRegression,
                         ::testing::Values(Floor{"building1", 40, 20, 0.94}, Floor{"building5", 40, 20, 0.94},
                                           Floor{"infinite_corridor", 40, 40, 0.95}, Floor{"building5", 10, 25, 0.93},
                                           Floor{"infinite_corridor", 10, 100, 0.94}),
                         [](const auto& info) {
                           return std::string(info.param.env) + "_w" + std::to_string(info.param.window);
                         });

TEST(SegmentRelocation, AWindowBeatsTheSingleScanWhereTheScanIsAmbiguous) {
  // The last frame alone and the 40-frame window ending there, on the corridor drive: the
  // window must be right wherever the scan is, and right more often.
  const testing::Dataset d = testing::shipped_dataset("infinite_corridor", "drive");
  const SonarLog& log = d.log;
  const SegmentRelocator relocator(d.map, thesis_sonar(d.config));
  int scan_right = 0, window_right = 0, lost = 0;
  for (int last = 239; last < int(log.frames.size()); last += 160) {
    const Pose2 truth = *log.frames[last].truth;
    const bool scan = right(relocator.relocate(observations(log, last, last)), truth);
    const bool window = right(relocator.relocate(observations(log, last - 39, last)), truth);
    scan_right += scan;
    window_right += window;
    lost += scan && !window;
  }
  EXPECT_GT(window_right, scan_right);
  EXPECT_LE(lost, 1);
}

TEST(SegmentRelocation, TheResultIsIdenticalForAnyThreadCount) {
  const testing::Dataset d = testing::shipped_dataset("building5", "drive");
  const SonarLog& log = d.log;
  std::vector<RelocationResult> results;
  for (const int threads : {1, 2, 3, 8}) {
    RelocationConfig config = d.config;
    config.threads = threads;
    const SegmentRelocator relocator(d.map, config);
    for (const int last : {59, 219, 339}) results.push_back(relocator.relocate(observations(log, last - 39, last)));
  }
  for (std::size_t k = 3; k < results.size(); ++k) testing::expect_identical(results[k % 3], results[k]);
}

// Seeded random windows of the shipped drives (random length 10, 20 or 40 frames, random last
// frame): the right place wins, top-1 within the evaluation's 0.10 m / 5 deg, in all but two
// windows of each drive (with the sensor model's per-type cones two 10-frame windows of the
// 250 m corridor, frames 65-74 and 74-83, put a look-alike place first; with the thesis's single
// cone one did).
TEST(SegmentRelocation, SeededRandomWindowsOfTheDrivesFindTheRightPlace) {
  for (const char* env : {"building1", "building5", "infinite_corridor"}) {
    const testing::Dataset d = testing::shipped_dataset(env, "drive");
    const SegmentRelocator relocator(d.map, d.config);
    std::mt19937_64 rng(2026);
    const int frames = static_cast<int>(d.log.frames.size());
    int windows = 0, wrong = 0;
    std::string missed;
    for (int trial = 0; trial < 6; ++trial) {
      const int length = std::array{10, 20, 40}[rng() % 3];
      const int last = length - 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(frames - length + 1));
      const Pose2 truth = *d.log.frames[last].truth;
      const RelocationResult r = relocator.relocate(observations(d.log, last - length + 1, last));
      ++windows;
      if (!right(r, truth)) {
        ++wrong;
        missed += " " + std::to_string(last - length + 1) + "-" + std::to_string(last);
      }
    }
    EXPECT_LE(wrong, 2) << env << ": " << wrong << " of " << windows << " wrong:" << missed;
  }
}

// A look-alike rival: building5 twice, the copy 500 m east. A 5-frame window searched to the
// end (search_below 1: the whole tree) finds both places with as many matches; the best is one
// of them, the other is among the solutions, and the result says it is ambiguous.
TEST(SegmentRelocation, ALookAlikeRivalIsReported) {
  const testing::Dataset d = testing::shipped_dataset("building5", "drive");
  FeatureMap twice = d.map;
  for (Feature f : d.map.features) {
    f.target.a.x() += 500.0;
    f.target.b.x() += 500.0;
    f.id = std::monostate{};
    twice.features.push_back(f);
  }
  SegmentConfig to_the_end;
  to_the_end.search_below = 1.0;
  const SegmentRelocator relocator(twice, d.config, to_the_end);
  std::mt19937_64 rng(7);
  const int frames = static_cast<int>(d.log.frames.size());
  const int last = 4 + static_cast<int>(rng() % static_cast<std::uint64_t>(frames - 4));
  const Pose2 truth = *d.log.frames[last].truth;
  const RelocationResult r = relocator.relocate(observations(d.log, last - 4, last));
  ASSERT_GE(r.solutions.size(), 2u) << last;
  const auto near = [&](const Pose2& p, double dx) {
    return std::hypot(p.x - truth.x - dx, p.y - truth.y) <= 0.10 &&
           std::abs(wrap_angle(p.theta - truth.theta)) <= 5.0 * std::numbers::pi / 180.0;
  };
  const Solution& best = r.solutions[0];
  const double other = near(best.pose, 0.0) ? 500.0 : 0.0;
  EXPECT_TRUE(near(best.pose, 500.0 - other)) << last;
  EXPECT_TRUE(std::any_of(r.solutions.begin() + 1, r.solutions.end(), [&](const Solution& s) {
    return near(s.pose, other) && s.matches + 2 >= best.matches;
  })) << last;
  EXPECT_TRUE(r.ambiguous) << last;
  // The drive's own map has no look-alike there.
  EXPECT_FALSE(SegmentRelocator(d.map, d.config).relocate(observations(d.log, last - 4, last)).ambiguous) << last;
}

// A segment that names one place must be right. Seeded random 20-frame windows of the real
// Infinite Corridor (pseudo-sonar from its laser, the map from its scans: data/real/, maps/real/),
// where the best place often explains a third of the returns and look-alikes along the corridor
// as many: each window either is right (1 m / 10 deg) or says it is ambiguous and lists a rival.
// Without the rival search (relocation/relocate.h, TreeOptions::rival) 14 of 49 windows (stride
// 40) named one place more than 1 m or 10 deg off, and here the window ending at frame 1903 one
// 42 m off.
TEST(SegmentRelocation, ARealSegmentThatNamesOnePlaceIsRight) {
  const std::string root = ECHOLOC_SOURCE_DIR;
  const FeatureMap map = read_map(root + "/maps/real/infinite_corridor_real.json");
  const SonarLog log = read_log(root + "/data/real/infinite_corridor-sonar.json");
  RelocationConfig config;
  config.min_range = log.min_range;
  config.max_range = log.max_range;
  const SegmentRelocator relocator(map, config);
  std::mt19937_64 rng(26);
  const int frames = static_cast<int>(log.frames.size());
  int sure = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const int last = 19 + static_cast<int>(rng() % static_cast<std::uint64_t>(frames - 19));
    const RelocationResult r = relocator.relocate(observations(log, last - 19, last));
    ASSERT_FALSE(r.solutions.empty()) << last;
    const Pose2 truth = *log.frames[last].truth, best = r.solutions.front().pose;
    const bool right = std::hypot(best.x - truth.x, best.y - truth.y) <= 1.0 &&
                       std::abs(wrap_angle(best.theta - truth.theta)) <= 10.0 * std::numbers::pi / 180.0;
    if (r.ambiguous) {
      EXPECT_GE(r.solutions.size(), 2u) << last;
    } else {
      EXPECT_TRUE(right) << "window ending at " << last << " names one place, "
                         << std::hypot(best.x - truth.x, best.y - truth.y) << " m off";
    }
    sure += !r.ambiguous;
  }
  EXPECT_GE(sure, 1);
}

TEST(SegmentRelocation, RefinesTheBestAsATrajectory) {
  // A 40-frame window of the corridor drive: the best solution carries its keyframes, the last
  // first (travelled 0) and older ones later, about a metre apart.
  const testing::Dataset d = testing::shipped_dataset("infinite_corridor", "drive");
  const RelocationResult r = relocate_window(d, 200, 239, SegmentConfig{});
  ASSERT_FALSE(r.solutions.empty());
  const auto& keyframes = r.solutions[0].trajectory;
  ASSERT_GE(keyframes.size(), 3u);
  EXPECT_LT(keyframes.front().travelled, 1.0);
  for (std::size_t k = 1; k < keyframes.size(); ++k) EXPECT_GT(keyframes[k].travelled, keyframes[k - 1].travelled);
  EXPECT_TRUE(right(r, *d.log.frames[239].truth));
}

TEST(SegmentRelocation, RejectsSharesOutsideTheirDomain) {
  const testing::Dataset d = testing::shipped_dataset("building5", "drive");
  SegmentConfig bad;
  bad.search_below = std::nan("");
  EXPECT_THROW(SegmentRelocator(d.map, d.config, bad), ConfigError);
  bad = SegmentConfig{};
  bad.search_margin_sigmas = -1.0;
  EXPECT_THROW(SegmentRelocator(d.map, d.config, bad), ConfigError);
}

}  // namespace
}  // namespace echoloc
