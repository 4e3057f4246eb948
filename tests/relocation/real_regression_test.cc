// Regression floors on real recorded data: the MIT Infinite Corridor and CSAIL Radish logs
// (data/real/raw/), their extracted feature maps (maps/real/) and pseudo-sonar logs
// (data/real/, scripts/make-real-datasets.sh). The building, its clutter and the path driven
// are real; the sonar is derived from the laser (data/pseudo_sonar.h), so only the front 10-11
// sonars of a B21 ring exist. Floors are the measured values less a margin of one or two
// scans or segments; a change to extraction, the pseudo-sonar or relocation that makes them
// worse fails here.
#include <string>

#include <gtest/gtest.h>

#include "data/observations.h"
#include "evaluation/evaluate.h"
#include "maps/feature_map.h"

namespace echoloc {
namespace {

struct Real {
  FeatureMap map;
  SonarLog log;
  RelocationConfig config;
};

Real load(const std::string& name) {
  const std::string root = ECHOLOC_SOURCE_DIR;
  Real r{
      read_map(root + "/maps/real/" + name + "_real.json"), read_log(root + "/data/real/" + name + "-sonar.json"), {}};
  r.config.min_range = r.log.min_range;
  r.config.max_range = r.log.max_range;
  return r;
}

// The share of all returns that the map explains at the true pose (Relocator::verify): how
// well the extracted map and the pseudo-sonar agree, whatever the search does (with the
// thesis's sonar, one 50-degree cone and r_e = 0.10 m, as when the floors were set: the default
// sensor model's 3-sigma gate explains 52 % of csail's returns and 39 % of the corridor's).
double explained_at_truth(const Real& r) {
  RelocationConfig c = r.config;
  c.sensor = SensorModel::single(50.0 * SensorModel::kDeg);
  c.range_tolerance = 0.10;
  c.min_matches = 2;
  const Relocator relocator(make_scene(r.map), c);
  int returns = 0, matched = 0;
  for (int k = 0; k < int(r.log.frames.size()); ++k) {
    const std::vector<Observation> obs = observations(r.log, k, k);
    const Pose2 truth = *r.log.frames[k].truth;
    const RelocationResult v = relocator.verify(obs, std::span<const Pose2>(&truth, 1), 0.05);
    returns += int(obs.size());
    matched += v.solutions.empty() ? 0 : v.solutions[0].matches;
  }
  return double(matched) / returns;
}

EvaluationSummary run(const Real& r, int window, int stride) {
  const Relocator relocator(make_scene(r.map), r.config);
  EvaluationConfig ec;
  ec.window = window;
  ec.stride = stride;
  return summarize(evaluate(search_method(relocator, r.log), r.log, ec));
}

struct Floor {
  const char* name;
  double explained;  // share of returns explained at the truth
  int scan_stride;   // single scans: every scan_stride-th frame
  double scan_top3;
  int window, window_stride;  // segments searched with every return
  double window_top1;
  double window_median_error;  // metres, top-1 (0: not checked)
};

class RealRegression : public ::testing::TestWithParam<Floor> {};

TEST_P(RealRegression, MapAndPseudoSonarAgreeAtTheTruth) {
  const Floor f = GetParam();
  const double e = explained_at_truth(load(f.name));
  EXPECT_GE(e, f.explained) << f.name << ": " << e;
}

TEST_P(RealRegression, SingleScansStayAboveTheirFloor) {
  const Floor f = GetParam();
  const EvaluationSummary s = run(load(f.name), 1, f.scan_stride);
  ASSERT_GT(s.segments, 60);
  EXPECT_GE(double(s.top3) / s.segments, f.scan_top3) << f.name << ": top-3 " << s.top3 << "/" << s.segments;
}

TEST_P(RealRegression, SegmentsStayAboveTheirFloor) {
  const Floor f = GetParam();
  const EvaluationSummary s = run(load(f.name), f.window, f.window_stride);
  ASSERT_GE(s.segments, 9);
  EXPECT_GE(double(s.top1) / s.segments, f.window_top1) << f.name << ": top-1 " << s.top1 << "/" << s.segments;
  if (f.window_median_error > 0.0) {
    EXPECT_LT(s.median_position_error, f.window_median_error) << f.name;
  }
  EXPECT_EQ(s.incomplete, 0);
}

// Measured 2026-12-14 (the README's real-data section has the full tables):
//   csail: 65.7 % of 2839 returns explained at the truth; single scans (every 4th) top-3
//     9/102; windows of 5 (stride 40, every return searched) top-1 8/11, median error 0.035 m.
//   infinite_corridor: 45.1 % of 6678 returns explained; single scans (every 20th) top-3 2/98
//     (a straight corridor leaves the front sonars nothing to hear: 79 of 98 scans have fewer
//     than N = 6 returns); windows of 10 (stride 160) top-1 3/13, most others the right heading
//     at a look-alike place along the corridor (median top-1 error 1.2 m).
INSTANTIATE_TEST_SUITE_P(Radish, RealRegression,
                         ::testing::Values(Floor{"csail", 0.63, 4, 0.065, 5, 40, 0.54, 0.10},
                                           Floor{"infinite_corridor", 0.43, 20, 0.01, 10, 160, 0.15, 0.0}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace echoloc
