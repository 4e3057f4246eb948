// Regression floors for segment (multi-vantage) relocation on the shipped drives
// (data/datasets/<env>-drive.json: realistic simulated sonar, drifting odometry, people):
// windows of 10 and 40 frames (1.5 and 6 m of travel at most), local map + alignment +
// verification with every return, and the later stages where that explains too little
// (pipeline/segment_relocation.h). Floors are the measured top-1 rates less a margin of about
// one segment in twenty.
#include <cmath>
#include <numbers>
#include <string>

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
// 41/41 at stride 40 (40/41 before segments the hypotheses explain poorly were searched in
// full, SegmentConfig::search_below). Window 10: building5 16/16 at stride 25,
// infinite_corridor 17/17 at stride 100; trusting the aligned poses whenever they explain half
// the returns (no last-frame search below SegmentConfig::scan_below) gave 14/16 and 14/17.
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

TEST(SegmentRelocation, ASparseLastFramesNearBestPosesSpareTheWholeTree) {
  // The corridor drive's window of frames 100-119: four local features, and a last frame of 8
  // returns whose best single-scan pose is a look-alike place. Its near-best poses (Delta 1)
  // hold the truth, which the window's returns pick, so the whole tree (13M pairings, 7 s)
  // never runs.
  testing::Dataset d = testing::shipped_dataset("infinite_corridor", "drive");
  d.config = thesis_sonar(d.config);
  const Pose2 truth = *d.log.frames[119].truth;
  const RelocationResult staged = relocate_window(d, 100, 119, SegmentConfig{});
  EXPECT_TRUE(right(staged, truth));
  // Without the near-best poses, the stages before the whole tree end at the look-alike place.
  SegmentConfig no_rescan;
  no_rescan.rescan_delta = 0;
  no_rescan.search_below = 0.0;
  const RelocationResult scans_only = relocate_window(d, 100, 119, no_rescan);
  EXPECT_FALSE(right(scans_only, truth));
  // The second search of the last frame costs about what the stages before it did (the whole
  // tree would pair 40 times as many).
  EXPECT_LT(staged.stats.pairings, 4 * scans_only.stats.pairings);
}

TEST(SegmentRelocation, VerifiedPosesConvergeBeforeTheWholeTreeIsJudgedNeeded) {
  // The corridor drive's window of frames 700-739 (6 m): the stages' best pose is the right
  // place with its heading 2.8 deg off, so after refine_rounds re-matches it explains only the
  // later frames (half the returns), too few to skip the whole tree (36M pairings, 35 s).
  // Verified again from its refined pose it explains three quarters, and the tree never runs.
  testing::Dataset d = testing::shipped_dataset("infinite_corridor", "drive");
  d.config = thesis_sonar(d.config);
  const Pose2 truth = *d.log.frames[739].truth;
  const double returns = double(observations(d.log, 700, 739).size());
  const auto share = [&](const RelocationResult& r) {
    return r.solutions.empty() ? 0.0 : r.solutions[0].matches / returns;
  };
  SegmentConfig before_tree;  // the stages before the whole tree, as they were
  before_tree.converge_rounds = 0;
  before_tree.search_below = 0.0;
  const RelocationResult unconverged = relocate_window(d, 700, 739, before_tree);
  const RelocationResult staged = relocate_window(d, 700, 739, SegmentConfig{});
  EXPECT_LT(share(unconverged), 0.55);
  EXPECT_GT(share(staged), 0.75);
  ASSERT_TRUE(right(staged, truth));
  EXPECT_LT(std::abs(wrap_angle(staged.solutions[0].pose.theta - truth.theta)), 1.0 * std::numbers::pi / 180.0);
  // Converging costs one more verification, not a search.
  EXPECT_EQ(staged.stats.pairings, unconverged.stats.pairings);
}

TEST(SegmentRelocation, ALastFramesSearchFromSixGeneratorsFindsTheSamePlaceWithFewerPairings) {
  // The building5 drive's windows ending at frames 184, 209, 259 and 284 (10 frames): their
  // aligned poses explain too little (under scan_below), so the last frame's own search adds
  // hypotheses. Pairing only that frame's first 6 returns (the default) ends every window right,
  // as the frame's exhaustive search (scan_generators = 0) does, with half the pairings in all.
  const testing::Dataset d = testing::shipped_dataset("building5", "drive");
  SegmentConfig exhaustive;
  exhaustive.scan_generators = 0;
  long long few_pairings = 0, all_pairings = 0;
  for (const int last : {184, 209, 259, 284}) {
    const Pose2 truth = *d.log.frames[last].truth;
    const RelocationResult few = relocate_window(d, last - 9, last, SegmentConfig{});
    const RelocationResult all = relocate_window(d, last - 9, last, exhaustive);
    EXPECT_TRUE(right(few, truth)) << last;
    EXPECT_TRUE(right(all, truth)) << last;
    few_pairings += few.stats.pairings;
    all_pairings += all.stats.pairings;
  }
  EXPECT_LT(few_pairings * 5, all_pairings * 3);  // measured: 0.56 M against 1.16 M
}

TEST(SegmentRelocation, AFramesSearchByWhatTheLocalMapHeardSparesPairings) {
  // The corridor drive at 10 frames, every 100th: where the local map fused at least 60 % of
  // a frame's returns (scan_by_kind), the frame's search first pairs each return only with
  // faces of its kind, and the frame's full search is paid only where that leaves too little
  // explained. Every window ends as right as with the full search alone, from 30 % fewer
  // pairings.
  const testing::Dataset d = testing::shipped_dataset("infinite_corridor", "drive");
  SegmentConfig never;
  never.scan_by_kind = 2.0;
  int windows = 0, by_kind_right = 0, full_right = 0;
  long long by_kind_pairings = 0, full_pairings = 0;
  for (int last = 9; last < static_cast<int>(d.log.frames.size()); last += 100) {
    const Pose2 truth = *d.log.frames[last].truth;
    const RelocationResult by_kind = relocate_window(d, last - 9, last, SegmentConfig{});
    const RelocationResult full = relocate_window(d, last - 9, last, never);
    ++windows;
    by_kind_right += right(by_kind, truth);
    full_right += right(full, truth);
    by_kind_pairings += by_kind.stats.pairings;
    full_pairings += full.stats.pairings;
  }
  EXPECT_GE(windows, 17);
  EXPECT_EQ(by_kind_right, full_right);
  EXPECT_GE(full_right, windows - 1);
  EXPECT_LT(by_kind_pairings * 4, full_pairings * 3);  // measured: 2.65 M against 3.76 M, 17/17 right
  SegmentConfig bad;
  bad.scan_by_kind = std::nan("");
  EXPECT_THROW(SegmentRelocator(d.map, d.config, bad), ConfigError);
}

TEST(SegmentRelocation, AWeakShareOfFewReturnsDoesNotEndTheSearch) {
  // The real Intel log's window of frames 460-469 (48 returns of the front sonars, pseudo-sonar
  // from the laser): the near-best poses of its last frame hold a wrong place explaining 25 of
  // them, just over half. With the plain share that ends the search; two standard deviations
  // of a share of 48 do not, and the whole tree finds the truth (39 of 48).
  const std::string root = ECHOLOC_SOURCE_DIR;
  const FeatureMap map = read_map(root + "/maps/real/intel_real.json");
  const SonarLog log = read_log(root + "/data/real/intel-sonar.json");
  RelocationConfig config = thesis_sonar({});
  config.min_range = log.min_range;
  config.max_range = log.max_range;
  const std::vector<Observation> obs = observations(log, 460, 469);
  const Pose2 truth = *log.frames[469].truth;
  const auto error = [&](double sigmas) {
    SegmentConfig segment;
    segment.search_margin_sigmas = sigmas;
    const RelocationResult r = SegmentRelocator(map, config, segment).relocate(obs);
    return r.solutions.empty() ? 1e9 : std::hypot(r.solutions[0].pose.x - truth.x, r.solutions[0].pose.y - truth.y);
  };
  EXPECT_GT(error(0.0), 1.0);
  EXPECT_LT(error(SegmentConfig{}.search_margin_sigmas), 0.10);
}

}  // namespace
}  // namespace echoloc
