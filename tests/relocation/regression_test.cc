// Regression floors on the shipped datasets (data/datasets/, made by scripts/make-datasets.sh:
// realistic simulated sonar with multi-bounce, crosstalk, range-growing noise and people). A
// change that makes relocation worse fails here. Floors are the measured top-1 rates less a
// margin of about three scans out of sixty.
#include <gtest/gtest.h>

#include "evaluation/evaluate.h"
#include "maps/feature_map.h"
#include "support/datasets.h"

namespace echoloc {
namespace {

struct Floor {
  const char* env;
  double top1, top3;  // measured 2026-12-14 (single scans, 60 per map), less the margin
};

class SingleScanRegression : public ::testing::TestWithParam<Floor> {};

TEST_P(SingleScanRegression, TopOneSuccessStaysAboveItsFloor) {
  const Floor f = GetParam();
  const testing::Dataset d = testing::shipped_dataset(f.env, "scans");
  const SonarLog& log = d.log;
  const Relocator relocator(make_scene(d.map), d.config);
  const EvaluationSummary s = summarize(evaluate(search_method(relocator, log), log, EvaluationConfig{}));
  ASSERT_EQ(s.segments, 60);
  EXPECT_GE(double(s.top1) / s.segments, f.top1) << f.env << ": top-1 " << s.top1 << "/" << s.segments;
  EXPECT_GE(double(s.top3) / s.segments, f.top3) << f.env << ": top-3 " << s.top3 << "/" << s.segments;
  EXPECT_LT(s.median_position_error, 0.05) << f.env;
}

// Measured: museum 90.0 / 90.0 %, building1 83.3 / 85.0 %, building5 80.0 / 81.7 %,
// infinite_corridor 80.0 / 85.0 % (top-1 / top-3).
INSTANTIATE_TEST_SUITE_P(Datasets, SingleScanRegression,
                         ::testing::Values(Floor{"museum", 0.85, 0.85}, Floor{"building1", 0.78, 0.80},
                                           Floor{"building5", 0.75, 0.76}, Floor{"infinite_corridor", 0.75, 0.80}),
                         [](const auto& info) { return std::string(info.param.env); });

}  // namespace
}  // namespace echoloc
