#include "data/sonar_log.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/errors.h"
#include "support/bad_inputs.h"

namespace echoloc {
namespace {

const std::string kData = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data";

using testing::input_error;

void expect_message(const std::string& message, const std::string& source, const std::string& where,
                    const std::string& problem) {
  testing::expect_message(message, source, where, problem, {"frame ", "sensor "});
}

void expect_parse_error(const std::string& text, const std::string& where, const std::string& problem,
                        const LogLimits& limits = {}) {
  SCOPED_TRACE(text.substr(0, 300));
  expect_message(input_error([&] { parse_log(text, "inline.json", limits); }), "inline.json", where, problem);
}

const std::string kSensors = R"("sensors": [{"x": 0.2, "y": 0, "theta": 0}, {"x": 0, "y": 0.2, "theta": 1.5}])";
const std::string kFrame0 = R"({"t": 0, "odom": [0, 0, 0], "ranges": [1, null]})";

// A two-sensor log with max_range 10 and the given frames.
std::string with_frames(const std::string& frames) {
  return R"({"format": "echoloc-log/1", )" + kSensors + R"(, "max_range": 10, "frames": [)" + frames + "]}";
}

// A log whose top-level members (other than format and frames) are `members`.
std::string with_members(const std::string& members) {
  return R"({"format": "echoloc-log/1", )" + members + R"(, "frames": [{"t": 0, "odom": [0, 0, 0], "ranges": [1]}]})";
}

void expect_same(const SonarLog& x, const SonarLog& y) {
  ASSERT_EQ(x.sensors.size(), y.sensors.size());
  for (std::size_t i = 0; i < x.sensors.size(); ++i) {
    EXPECT_EQ(x.sensors[i].x, y.sensors[i].x);
    EXPECT_EQ(x.sensors[i].y, y.sensors[i].y);
    EXPECT_EQ(x.sensors[i].theta, y.sensors[i].theta);
  }
  EXPECT_EQ(x.min_range, y.min_range);
  EXPECT_EQ(x.max_range, y.max_range);
  ASSERT_EQ(x.frames.size(), y.frames.size());
  for (std::size_t k = 0; k < x.frames.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const Frame& a = x.frames[k];
    const Frame& b = y.frames[k];
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.odom.x, b.odom.x);
    EXPECT_EQ(a.odom.y, b.odom.y);
    EXPECT_EQ(a.odom.theta, b.odom.theta);
    EXPECT_EQ(a.ranges, b.ranges);
    ASSERT_EQ(a.truth.has_value(), b.truth.has_value());
    if (a.truth) {
      EXPECT_EQ(a.truth->x, b.truth->x);
      EXPECT_EQ(a.truth->y, b.truth->y);
      EXPECT_EQ(a.truth->theta, b.truth->theta);
    }
  }
}

// ---------------------------------------------------------------------------------------------

TEST(SonarLog, ReadsTheGoodLog) {
  const SonarLog log = read_log(kData + "/good-log.json");
  ASSERT_EQ(log.sensors.size(), 2u);
  EXPECT_EQ(log.sensors[0].x, 0.2);
  EXPECT_EQ(log.sensors[1].y, 0.2);
  EXPECT_EQ(log.sensors[1].theta, std::numbers::pi / 2);
  EXPECT_EQ(log.min_range, 0.15);
  EXPECT_EQ(log.max_range, 10.0);
  ASSERT_EQ(log.frames.size(), 3u);
  EXPECT_EQ(log.frames[1].t, 0.5);
  EXPECT_EQ(log.frames[1].odom.x, 1.0);
  EXPECT_EQ(log.frames[0].ranges, (std::vector<std::optional<double>>{3.8, 2.8}));
  EXPECT_EQ(log.frames[1].ranges, (std::vector<std::optional<double>>{std::nullopt, 2.8}));
  EXPECT_EQ(log.frames[2].ranges, (std::vector<std::optional<double>>{1.3, std::nullopt}));
  ASSERT_TRUE(log.frames[0].truth);
  EXPECT_EQ(log.frames[0].truth->x, 0.5);
  EXPECT_FALSE(log.frames[1].truth);
  ASSERT_TRUE(log.frames[2].truth);
  EXPECT_EQ(log.frames[2].truth->theta, std::numbers::pi / 2);
}

TEST(SonarLog, RoundTripsThroughCanonicalJson) {
  const SonarLog log = read_log(kData + "/good-log.json");
  const std::string text = to_json(log);
  const SonarLog again = parse_log(text, "canonical");
  expect_same(log, again);
  EXPECT_EQ(to_json(again), text);
  EXPECT_NE(text.find("\"ranges\":[null,2.8]"), std::string::npos) << text;
  // truth only where present
  std::size_t truths = 0;
  for (auto p = text.find("truth"); p != std::string::npos; p = text.find("truth", p + 1)) ++truths;
  EXPECT_EQ(truths, 2u);
}

TEST(SonarLog, RoundTripKeepsFullPrecision) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::uniform_real_distribution<double> r(0.0, 10.0);
  SonarLog log;
  log.min_range = 0.1234567890123456;
  log.max_range = 9.87654321987654321;
  for (int i = 0; i < 5; ++i) log.sensors.push_back({u(rng), u(rng), u(rng)});
  double t = 0.0;
  for (int k = 0; k < 300; ++k) {
    Frame f;
    t += r(rng) * 1e-3;
    f.t = t;
    f.odom = {u(rng), u(rng), u(rng)};
    for (int i = 0; i < 5; ++i) {
      if ((k + i) % 4 == 0) {
        f.ranges.emplace_back(std::nullopt);
      } else {
        f.ranges.emplace_back(std::min(r(rng), log.max_range));
      }
    }
    if (k % 2) f.truth = Pose2{u(rng), u(rng), u(rng)};
    log.frames.push_back(f);
  }
  log.frames[3].ranges[1] = log.max_range;  // exactly the limit is accepted
  log.frames[4].ranges[1] = 0.0;
  expect_same(log, parse_log(to_json(log), "random"));
}

TEST(SonarLog, WriteThenReadFile) {
  const SonarLog log = read_log(kData + "/good-log.json");
  const auto dir = std::filesystem::temp_directory_path() / ("echoloc-data-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "log.json").string();
  write_log(log, path);
  expect_same(log, read_log(path));
  std::filesystem::remove_all(dir);
  EXPECT_THROW(write_log(log, "/nonexistent-dir/x/log.json"), Error);
}

TEST(SonarLog, AcceptsOptionalAndEdgeCaseValues) {
  const SonarLog log = parse_log(with_frames(
                                     R"({"t": 0, "odom": [0, 0, 0], "ranges": [0, null], "truth": null, "extra": 1},
         {"t": 0, "odom": [1, 2, 3], "ranges": [10, 0.01]})"),
                                 "x");
  EXPECT_EQ(log.min_range, 0.0);  // default
  ASSERT_EQ(log.frames.size(), 2u);
  EXPECT_FALSE(log.frames[0].truth);  // null truth = absent
  EXPECT_EQ(log.frames[1].t, 0.0);    // equal times are in order
  EXPECT_EQ(log.frames[1].ranges[0], 10.0);
  EXPECT_EQ(log.frames[1].ranges[1], 0.01);  // below min_range: kept, it was measured
}

// Each malformed file of tests/data/bad/log-*.json against its README row.
TEST(SonarLog, RejectsEveryBadFixtureAsDocumented) {
  const std::vector<testing::BadInput> rows = testing::bad_inputs("log-");
  EXPECT_GE(rows.size(), 10u);
  for (const testing::BadInput& f : rows) {
    SCOPED_TRACE(f.file);
    const std::string path = testing::kBadInputs + "/" + f.file;
    expect_message(input_error([&] { read_log(path); }), path, f.where, f.problem);
  }
  testing::expect_table_covers_every_file("log-");
}

TEST(SonarLog, RejectsMalformedTopLevels) {
  expect_parse_error("", "", "not JSON: syntax error at byte 1");
  expect_parse_error("42", "", "top level must be a JSON object, got 42");
  expect_parse_error(R"({"sensors": []})", "", "\"format\" is missing (expected echoloc-log/1)");
  expect_parse_error(R"({"format": "echoloc-log/2"})", "", "format 'echoloc-log/2' is not supported");
  expect_parse_error(with_members(R"("sensors": {"x": 0, "y": 0, "theta": 0}, "max_range": 10)"), "",
                     "\"sensors\" must be an array, got an object");
  expect_parse_error(with_members(R"("sensors": [{"x": 0, "y": 0, "theta": 0}, 7], "max_range": 10)"), "sensor 1",
                     "expected an object, got 7");
  expect_parse_error(with_members(R"("sensors": [{"x": "0", "y": 0, "theta": 0}], "max_range": 10)"), "sensor 0",
                     "\"x\" must be a finite number, got string '0'");
  expect_parse_error(with_members(R"("sensors": [{"x": 0, "y": null, "theta": 0}], "max_range": 10)"), "sensor 0",
                     "\"y\" must be a finite number, got null");
  expect_parse_error(with_members(R"("sensors": [{"x": 0, "y": 0, "theta": 1e500}], "max_range": 10)"), "sensor 0",
                     "not JSON: number out of range");
  expect_parse_error(with_members(R"("sensors": [{"x": 0, "y": 0, "theta": 0}], "max_range": "10")"), "",
                     "\"max_range\" must be a finite number, got string '10'");
  expect_parse_error(with_members(R"("sensors": [{"x": 0, "y": 0, "theta": 0}], "min_range": null, "max_range": 10)"),
                     "", "\"min_range\" must be a finite number, got null");
  expect_parse_error(with_members(R"("sensors": [{"x": 0, "y": 0, "theta": 0}], "min_range": 1, "max_range": 1)"), "",
                     "\"max_range\" = 1.0 must be greater than \"min_range\" = 1.0");
  expect_parse_error(with_members(R"("sensors": [{"x": 0, "y": 0, "theta": 0}], "max_range": 0)"), "",
                     "\"max_range\" = 0.0 must be greater than \"min_range\" = 0.0");
  expect_parse_error(R"({"format": "echoloc-log/1", )" + kSensors + R"(, "max_range": 10, "frames": {}})", "",
                     "\"frames\" must be an array, got an object");
  expect_parse_error(R"({"format": "echoloc-log/1", )" + kSensors + R"(, "max_range": 10})", "",
                     "\"frames\" is missing");
}

TEST(SonarLog, RejectsMalformedFrames) {
  expect_parse_error(with_frames(kFrame0 + R"(, {"t": "1", "odom": [0, 0, 0], "ranges": [1, 1]})"), "frame 1",
                     "\"t\" must be a finite number, got string '1'");
  expect_parse_error(with_frames(kFrame0 + R"(, {"t": -1, "odom": [0, 0, 0], "ranges": [1, 1]})"), "frame 1",
                     "t = -1.0 is before frame 0's t = 0.0 (frames out of time order)");
  expect_parse_error(with_frames(R"({"t": 0, "ranges": [1, 1]})"), "frame 0", "\"odom\" is missing");
  expect_parse_error(with_frames(R"({"t": 0, "odom": [0, 0, null], "ranges": [1, 1]})"), "frame 0",
                     "\"odom\"[2] must be a finite number, got null");
  expect_parse_error(with_frames(R"({"t": 0, "odom": [0, 0, 0, 0], "ranges": [1, 1]})"), "frame 0",
                     "\"odom\" must be an array of 3 numbers, got an array of 4 elements");
  expect_parse_error(with_frames(kFrame0 + R"(, {"t": 1, "odom": [0, 0, 0], "ranges": 1})"), "frame 1",
                     "\"ranges\" must be an array, got 1");
  expect_parse_error(with_frames(kFrame0 + R"(, {"t": 1, "odom": [0, 0, 0], "ranges": [1, 2, 3]})"), "frame 1",
                     "ranges has 3 entries, expected 2 (one per sensor)");
  expect_parse_error(with_frames(kFrame0 + R"(, {"t": 1, "odom": [0, 0, 0], "ranges": []})"), "frame 1",
                     "ranges has 0 entries, expected 2 (one per sensor)");
  expect_parse_error(with_frames(R"({"t": 1, "odom": [0, 0, 0], "ranges": [-0.001, 1]})"), "frame 0",
                     "ranges[0] = -0.001 is negative (sensor 0)");
  expect_parse_error(with_frames(R"({"t": 1, "odom": [0, 0, 0], "ranges": [1, 10.000001]})"), "frame 0",
                     "ranges[1] = 10.000001 exceeds max_range 10.0 (sensor 1)");
  expect_parse_error(with_frames(R"({"t": 1, "odom": [0, 0, 0], "ranges": [1, [2]]})"), "frame 0",
                     "ranges[1] must be a number or null, got an array of 1 element (sensor 1)");
  expect_parse_error(with_frames(R"({"t": 1, "odom": [0, 0, 0], "ranges": [false, 1]})"), "frame 0",
                     "ranges[0] must be a number or null, got false (sensor 0)");
  expect_parse_error(with_frames(R"({"t": 1, "odom": [0, 0, 0], "ranges": [1, 1], "truth": "here"})"), "frame 0",
                     "\"truth\" must be an array of 3 numbers, got string 'here'");
  expect_parse_error(with_frames(kFrame0 + "," + kFrame0 + ", {\"t\": 1, \"odom\": [0, 0, 0], \"ranges\": [1, 1],}"),
                     "frame 2", "not JSON: syntax error");
  expect_parse_error(with_frames(kFrame0 + ", " + std::string(1'000'000, '[')), "frame 1",
                     "JSON nested deeper than 64 levels");
}

TEST(SonarLog, EnforcesLimits) {
  LogLimits limits;
  limits.max_sensors = 1;
  expect_parse_error(with_frames(kFrame0), "", "\"sensors\" has 2 entries, more than the limit of 1", limits);
  limits = {};
  limits.max_frames = 1;
  expect_parse_error(with_frames(kFrame0 + "," + kFrame0), "", "\"frames\" has 2 entries, more than the limit of 1",
                     limits);
  limits = {};
  limits.max_range_limit = 5;
  expect_parse_error(with_frames(kFrame0), "", "\"max_range\" = 10.0 exceeds the limit of 5.0 m", limits);
  limits = {};
  limits.max_bytes = 50;
  expect_parse_error(with_frames(kFrame0), "", "larger than the limit of 50 bytes", limits);
  const std::string path = kData + "/good-log.json";
  expect_message(
      input_error([&] { read_log(path, limits); }), path, "",
      "file is " + std::to_string(std::filesystem::file_size(path)) + " bytes, larger than the limit of 50 bytes");
}

TEST(SonarLog, RejectsUnreadableFiles) {
  const std::string missing = kData + "/no-such-log.json";
  expect_message(input_error([&] { read_log(missing); }), missing, "", "cannot open: No such file or directory");
  expect_message(input_error([&] { read_log(kData); }), kData, "", "is a directory");
}

TEST(SonarLog, ParsesLargeLogsInLinearTime) {
  // 200000 frames: a parser that rescans the frame list per frame would take minutes.
  std::string text = R"({"format": "echoloc-log/1", )" + kSensors + R"(, "max_range": 10, "frames": [)";
  for (int k = 0; k < 200000; ++k) {
    text += (k ? "," : "");
    text += R"({"t": )" + std::to_string(k) + R"(, "odom": [0.5, 0.25, 0.125], "ranges": [1.5, null]})";
  }
  text += "]}";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(parse_log(text, "big").frames.size(), 200000u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

}  // namespace
}  // namespace echoloc
