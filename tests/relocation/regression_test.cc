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

// Measured 2026-12-18 with the per-type sensor model and its noise gate (docs/sensor-model.md):
// museum 100 / 100 %, building1 96.7 / 96.7 %, building5 98.3 / 98.3 %, lobby7 85.0 / 93.3 %,
// infinite_corridor 91.7 / 93.3 % (top-1 / top-3; before, with the thesis's single 50-degree
// cone and r_e = 0.10 m: 88.3 / 88.3, 83.3 / 85.0, 80.0 / 81.7, 73.3 / 78.3, 80.0 / 83.3).
INSTANTIATE_TEST_SUITE_P(Datasets, SingleScanRegression,
                         ::testing::Values(Floor{"museum", 0.95, 0.95}, Floor{"building1", 0.91, 0.91},
                                           Floor{"building5", 0.93, 0.93}, Floor{"lobby7", 0.80, 0.88},
                                           Floor{"infinite_corridor", 0.86, 0.88}),
                         [](const auto& info) { return std::string(info.param.env); });

}  // namespace
}  // namespace echoloc
