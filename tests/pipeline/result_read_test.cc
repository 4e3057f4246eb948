// Reading results back (pipeline/result_json.h: parse_result, to_relocation_result): what
// result_json writes reads back the same, and every malformed result fails with one line
// "<source>: <where>: <problem>" as the map and log readers do.
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "data/observations.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"
#include "pipeline/result_json.h"
#include "support/bad_inputs.h"

namespace echoloc {
namespace {

const std::string kData = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data";

void expect_rejected(const std::string& text, const std::string& where, const std::string& problem) {
  SCOPED_TRACE(text);
  const std::string message = testing::input_error([&] { parse_result(text, "r.json"); });
  testing::expect_message(message, "r.json", where, problem, {"solution "});
}

TEST(ResultRead, WhatIsWrittenReadsBack) {
  const FeatureMap map = read_map(kData + "/good-map.json");
  const SonarLog log = read_log(kData + "/good-log.json");
  const std::vector<Observation> obs = observations(log, 0, 2);
  RelocationResult r;
  r.complete = false;
  r.solutions.push_back({{0.5, 0.5, 0.1}, 2, 0.012, 3, {{0, 1, 0.01}, {3, 2, -0.02}}});
  r.solutions.push_back({{3.5, 2.5, -std::numbers::pi / 2}, 1, 0.0, 1, {{1, 7, 0.0}}});
  const ResultRecord record = parse_result(result_json(0, 2, r, 12.5, map, obs).dump(), "r.json");
  EXPECT_EQ(record.first, 0);
  EXPECT_EQ(record.last, 2);
  EXPECT_DOUBLE_EQ(record.elapsed_ms, 12.5);
  EXPECT_FALSE(record.complete);
  ASSERT_EQ(record.solutions.size(), 2u);
  EXPECT_EQ(record.solutions[0].matched[1].frame, obs[3].frame);
  EXPECT_EQ(record.solutions[0].matched[1].sensor, obs[3].sensor_index);

  const RelocationResult back = to_relocation_result(record, map, obs, "r.json");
  ASSERT_EQ(back.solutions.size(), 2u);
  EXPECT_FALSE(back.complete);
  for (std::size_t k = 0; k < 2; ++k) {
    const Solution &a = r.solutions[k], &b = back.solutions[k];
    EXPECT_NEAR(a.pose.x, b.pose.x, 1e-6);
    EXPECT_NEAR(a.pose.y, b.pose.y, 1e-6);
    EXPECT_NEAR(a.pose.theta, b.pose.theta, 1e-6);
    EXPECT_EQ(a.matches, b.matches);
    EXPECT_NEAR(a.rms, b.rms, 1e-6);
    EXPECT_EQ(a.cluster_size, b.cluster_size);
    ASSERT_EQ(a.assignment.size(), b.assignment.size());
    for (std::size_t i = 0; i < a.assignment.size(); ++i) {
      EXPECT_EQ(a.assignment[i].observation, b.assignment[i].observation);
      EXPECT_EQ(a.assignment[i].target, b.assignment[i].target);
      EXPECT_NEAR(a.assignment[i].residual, b.assignment[i].residual, 1e-6);
    }
  }
  // Without the log's returns, matched returns are left out; features are still checked.
  EXPECT_TRUE(to_relocation_result(record, map, {}, "r.json").solutions[0].assignment.empty());
}

TEST(ResultRead, AlignmentResultsNeedNoFrames) {
  const ResultRecord r = parse_result(
      R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "matches": 3, "matched": [{"feature": 4, "local_feature": 0}]}]})",
      "a.json");
  EXPECT_EQ(r.first, -1);
  ASSERT_EQ(r.solutions.size(), 1u);
  EXPECT_EQ(r.solutions[0].matched[0].local_feature, 0);
  EXPECT_EQ(parse_result(R"({"first": 3, "last": 3, "solutions": []})", "e.json").solutions.size(), 0u);
}

TEST(ResultRead, RejectsMalformedResults) {
  expect_rejected(R"({"solutions": [)", "solution 0", "not JSON: syntax error");
  expect_rejected(R"({"solutions": [{"x": 1, "y": 2, "theta": 0}, {"x": 1,]})", "solution 1", "not JSON: syntax error");
  expect_rejected(R"([{"x": 1}])", "-", "top level must be a JSON object");
  expect_rejected(R"({"first": 0, "last": 0})", "-", "\"solutions\" is missing");
  expect_rejected(R"({"solutions": {}})", "-", "\"solutions\" must be an array, got an object");
  expect_rejected(R"({"first": 4, "last": 2, "solutions": []})", "-", "\"first\" 4 comes after \"last\" 2");
  expect_rejected(R"({"first": 4, "solutions": []})", "-", "\"last\" is missing");
  expect_rejected(R"({"first": -1, "last": 2, "solutions": []})", "-",
                  "\"first\" must be a non-negative integer, got -1");
  expect_rejected(R"({"solutions": [], "elapsed_ms": -3})", "-", "\"elapsed_ms\" must be >= 0");
  expect_rejected(R"({"solutions": [], "complete": "yes"})", "-", "\"complete\" must be true or false");
  expect_rejected(R"({"solutions": [3]})", "solution 0", "expected an object, got 3");
  expect_rejected(R"({"solutions": [{"y": 2, "theta": 0}]})", "solution 0", "\"x\" is missing");
  expect_rejected(R"({"solutions": [{"x": null, "y": 2, "theta": 0}]})", "solution 0",
                  "\"x\" must be a finite number, got null (NaN and infinity are not allowed)");
  expect_rejected(R"({"solutions": [{"x": 1, "y": 2, "theta": 1e999}]})", "solution 0", "number out of range");
  expect_rejected(R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "matches": 2.5}]})", "solution 0",
                  "\"matches\" must be a non-negative integer, got 2.5");
  expect_rejected(R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "matches": 4294967296}]})", "solution 0",
                  "\"matches\" 4294967296 is too large");
  expect_rejected(R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "rms": -1}]})", "solution 0", "\"rms\" must be >= 0");
  expect_rejected(R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "matched": {}}]})", "solution 0",
                  "\"matched\" must be an array");
  expect_rejected(R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "matched": [{"frame": 0, "sensor": 1}]}]})",
                  "solution 0: matched 0", "\"feature\" is missing");
  expect_rejected(R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "matched": [{"feature": 2, "frame": 0}]}]})",
                  "solution 0: matched 0", "a matched return needs \"frame\" and \"sensor\"");
  expect_rejected(
      R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "matched": [{"feature": 2, "frame": 0, "sensor": "a"}]}]})",
      "solution 0: matched 0", "\"sensor\" must be a non-negative integer, got string 'a'");
  std::string deep = R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "extra": )";
  deep += std::string(100, '[') + std::string(100, ']') + "}]}";
  expect_rejected(deep, "solution 0", "JSON nested deeper than 64 levels");
  EXPECT_NE(testing::input_error([] { read_result(kData + "/no-such-result.json"); }).find("cannot open"),
            std::string::npos);
}

TEST(ResultRead, RejectsMatchesOutsideTheMapOrTheLog) {
  const FeatureMap map = read_map(kData + "/good-map.json");
  const SonarLog log = read_log(kData + "/good-log.json");
  const std::vector<Observation> obs = observations(log, 0, 0);  // frame 0: sensors 0 and 1
  const auto message = [&](const std::string& matched) {
    const ResultRecord r =
        parse_result(R"({"solutions": [{"x": 1, "y": 2, "theta": 0, "matched": [)" + matched + "]}]}", "r.json");
    return testing::input_error([&] { to_relocation_result(r, map, obs, "r.json"); });
  };
  testing::expect_message(message(R"({"feature": 8, "frame": 0, "sensor": 0})"), "r.json", "solution 0: matched 0",
                          "feature 8 is not in the map (8 features)");
  testing::expect_message(message(R"({"feature": 1, "frame": 2, "sensor": 0})"), "r.json", "solution 0: matched 0",
                          "frame 2 sensor 0 is not a return of the log's frames used");
}

}  // namespace
}  // namespace echoloc
