// Scoring segments against a log's truth (evaluation/evaluate.h): ranks, and the results that
// name one place (one solution, not ambiguous), counted wrong by the tracker's false-lock
// yardstick (1 m / 10 deg) whatever their rank.
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evaluation/evaluate.h"

namespace echoloc {
namespace {

Solution at(double x, double y, double theta) {
  Solution s;
  s.pose = {x, y, theta};
  s.matches = 10;
  return s;
}

TEST(Evaluate, CountsTheResultsThatNameOnePlaceAndThoseThatAreWrong) {
  SonarLog log;
  log.sensors = {{0.0, 0.0, 0.0}};
  for (int k = 0; k < 6; ++k) log.frames.push_back({double(k), {}, {2.0}, Pose2{1.0, 2.0, 0.5}});
  const double deg = std::numbers::pi / 180.0;
  // Frame k's result: right; 2 m off; 20 deg off; 0.5 m / 8 deg off (not right, not wrong);
  // wrong but ambiguous with its rival; two places without the flag (several places fit).
  const std::vector<RelocationResult> results = [&] {
    std::vector<RelocationResult> r(6);
    r[0].solutions = {at(1.02, 2.0, 0.5)};
    r[1].solutions = {at(3.0, 2.0, 0.5)};
    r[2].solutions = {at(1.0, 2.0, 0.5 + 20 * deg)};
    r[3].solutions = {at(1.5, 2.0, 0.5 + 8 * deg)};
    r[4].solutions = {at(9.0, 2.0, 0.5), at(1.0, 2.0, 0.5)};
    r[4].ambiguous = true;
    r[5].solutions = {at(9.0, 2.0, 0.5), at(1.0, 2.0, 0.5)};
    return r;
  }();
  const SegmentMethod method = [&](int, int last) { return results[last]; };
  const std::vector<SegmentOutcome> outcomes = evaluate(method, log, EvaluationConfig{});
  ASSERT_EQ(outcomes.size(), 6u);
  const std::vector<bool> one = {true, true, true, true, false, false}, wrong = {false, true, true, false, false, false};
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(outcomes[k].one_place, one[k]) << k;
    EXPECT_EQ(outcomes[k].one_place_wrong, wrong[k]) << k;
  }
  const EvaluationSummary s = summarize(outcomes);
  EXPECT_EQ(s.top1, 1);
  EXPECT_EQ(s.top3, 3);
  EXPECT_EQ(s.one_place, 4);
  EXPECT_EQ(s.one_place_wrong, 2);
  EXPECT_NE(summary_table("t", s).find("one place named          4, of them wrong (>1 m/10d) 2"), std::string::npos)
      << summary_table("t", s);
  const nlohmann::json j = summary_json(s, outcomes);
  EXPECT_EQ(j["one_place"], 4);
  EXPECT_EQ(j["one_place_wrong"], 2);
  EXPECT_EQ(j["per_segment"][4]["ambiguous"], true);
  EXPECT_EQ(j["per_segment"][5]["ambiguous"], false);
}

}  // namespace
}  // namespace echoloc
