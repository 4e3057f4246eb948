// Scoring segments against a log's truth (evaluation/evaluate.h): ranks, and the results that
// name one place (one solution, not ambiguous), counted wrong by the tracker's false-lock
// yardstick (1 m / 10 deg) whatever their rank.
#include <numbers>
#include <utility>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evaluation/evaluate.h"
#include "geometry/errors.h"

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

// The segments of frames first..last only (a later visit: a log's second half), in the log's
// frame numbers, with the whole log's rule for windows and strides.
TEST(Evaluate, ScoresTheSegmentsOfARangeOfFrames) {
  SonarLog log;
  log.sensors = {{0.0, 0.0, 0.0}};
  for (int k = 0; k < 20; ++k) log.frames.push_back({double(k), {}, {2.0}, Pose2{1.0, 2.0, 0.5}});
  EvaluationConfig c;
  c.window = 4, c.stride = 3, c.first = 3, c.last = 12;
  const std::vector<SegmentSpan> spans = evaluation_spans(log, c);
  ASSERT_EQ(spans.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(spans[k].first, 3 + 3 * k);
    EXPECT_EQ(spans[k].last, 6 + 3 * k);
  }
  c.last = -1;  // to the log's end
  EXPECT_EQ(evaluation_spans(log, c).back().last, 18);
  const SegmentMethod method = [](int, int) { return RelocationResult{}; };
  EXPECT_EQ(evaluate(method, log, c).front().first, 3);
  for (const auto& [first, last] : {std::pair{-1, 5}, {5, 20}, {6, 5}}) {
    c.first = first, c.last = last;
    EXPECT_THROW(evaluation_spans(log, c), ConfigError) << first << ".." << last;
  }
  c.first = 10, c.last = 12;  // three frames, a window of four
  EXPECT_THROW(evaluation_spans(log, c), ConfigError);
}

}  // namespace
}  // namespace echoloc
