// `echoloc map extract` and `echoloc import carmen` end to end, on the CARMEN samples of
// tests/data/carmen/ (cuts of the real Radish logs): they write a valid map and a valid log and
// print their figures as one JSON line; bad input and bad usage fail with one line on stderr
// and the documented exit status (1 input, 2 usage).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "data/sonar_log.h"
#include "maps/feature_map.h"
#include "support/scratch.h"
#include "support/subprocess.h"

namespace echoloc {
namespace {

namespace fs = std::filesystem;
using testing::expect_failure;
using testing::ProcessOutcome;

const std::string kSamples = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data/carmen/";

fs::path scratch(const std::string& name) { return testing::scratch_dir("real cli test") / name; }

ProcessOutcome run(const std::vector<std::string>& args) {
  return testing::run_process(ECHOLOC_BINARY, args, std::chrono::seconds(60));
}

TEST(MapExtractCli, BuildsAMapFromACarmenLog) {
  const std::string map = scratch("csail map.json").string(), svg = scratch("csail.svg").string();
  const ProcessOutcome r = run({"map", "extract", "--carmen", kSamples + "csail-sample.log", "--out", map, "--svg", svg,
                                "--min-scans", "2", "--name", "csail <sample> & \"co\""});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.err, "") << r;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scans"], 12);
  EXPECT_GT(j["points"].get<int>(), 3000);
  EXPECT_GT(j["planes"].get<int>(), 5);
  EXPECT_EQ(j["features"].get<int>(),
            j["planes"].get<int>() + j["corners"].get<int>() + j["edges"].get<int>() + j["cylinders"].get<int>());
  EXPECT_GT(j["explained"].get<double>(), 0.3);
  EXPECT_LE(j["explained"].get<double>(), 1.0);
  const FeatureMap m = read_map(map);
  EXPECT_EQ(int(m.features.size()), j["features"].get<int>());
  EXPECT_EQ(m.name, "csail <sample> & \"co\"");
  // The picture is well-formed XML whatever the map's name: one line per wall, one dot per
  // corner, edge or cylinder, the name in its title.
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(svg.c_str())) << svg;
  const pugi::xml_node root = doc.child("svg");
  EXPECT_EQ(std::string(root.child_value("title")).rfind(m.name + ":", 0), 0u) << root.child_value("title");
  int lines = 0, circles = 0;
  for (const pugi::xml_node n : root.children()) {
    lines += std::string(n.name()) == "line";
    circles += std::string(n.name()) == "circle";
  }
  EXPECT_EQ(lines, j["planes"].get<int>());
  EXPECT_EQ(circles, j["corners"].get<int>() + j["edges"].get<int>() + j["cylinders"].get<int>());
}

TEST(MapExtractCli, UsesEveryNthScanAndTheGivenName) {
  const std::string map = scratch("ic.json").string();
  const ProcessOutcome r = run({"map", "extract", "--carmen", kSamples + "infinite-corridor-sample.log", "--out", map,
                                "--every", "2", "--offset", "1", "--min-scans", "1", "--name", "corridor"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(nlohmann::json::parse(r.out)["scans"], 6);
  EXPECT_EQ(read_map(map).name, "corridor");
}

TEST(MapExtractCli, BuildsAMapFromASonarLogWithTruth) {
  const std::string map = scratch("from log.json").string();
  const ProcessOutcome r = run({"map", "extract", "--log",
                                std::string(ECHOLOC_SOURCE_DIR) + "/data/datasets/building1-drive.json", "--out", map});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_GT(nlohmann::json::parse(r.out)["planes"].get<int>(), 5);
  EXPECT_NO_THROW(read_map(map));
}

TEST(MapExtractCli, BadInputAndUsage) {
  const std::string out = scratch("never.json").string();
  expect_failure(run({"map", "extract", "--out", out}), 2, "--carmen");
  expect_failure(run({"map", "extract", "--carmen", kSamples + "csail-sample.log", "--log", "x", "--out", out}), 2,
                 "exactly one");
  expect_failure(run({"map", "extract", "--carmen", kSamples + "csail-sample.log"}), 2, "--out");
  expect_failure(run({"map", "extract", "--carmen", kSamples + "csail-sample.log", "--out", out, "--every", "0"}), 2,
                 "--every");
  expect_failure(
      run({"map", "extract", "--carmen", kSamples + "csail-sample.log", "--out", out, "--merge-distance", "0"}), 2,
      "merge_distance");
  expect_failure(run({"map", "extract", "--carmen", scratch("missing.log").string(), "--out", out}), 1, "missing.log");
  const std::string bad = scratch("bad.log").string();
  std::ofstream(bad) << "ODOM 0 0 0 0 0 0 0 h 0\nFLASER 3 1.0 2.0 x 0 0 0 0 0 0 0 h 0\n";
  expect_failure(run({"map", "extract", "--carmen", bad, "--out", out}), 1, "line 2");
  EXPECT_FALSE(fs::exists(out));
}

TEST(ImportCarmenCli, WritesAPseudoSonarLog) {
  const std::string log = scratch("intel log.json").string();
  const ProcessOutcome r =
      run({"import", "carmen", "--in", kSamples + "intel-sample.log.gz", "--out", log, "--seed", "3"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.err, "") << r;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const SonarLog l = read_log(log);
  EXPECT_EQ(l.frames.size(), 12u);
  EXPECT_EQ(l.sensors.size(), 10u);  // 180 beams, -90..+89 degrees: the B21's -75..+60 sonars
  EXPECT_EQ(j["frames"], 12);
  EXPECT_EQ(j["sensors"], 10);
  int echoes = 0;
  for (const Frame& f : l.frames) {
    EXPECT_TRUE(f.truth);
    for (const auto& range : f.ranges) echoes += range.has_value();
  }
  EXPECT_EQ(j["echoes"], echoes);
  EXPECT_EQ(j["plane"].get<int>() + j["corner"].get<int>() + j["edge"].get<int>() + j["cylinder"].get<int>() +
                j["clutter"].get<int>(),
            echoes);
}

TEST(ImportCarmenCli, OptionsChangeTheRingAndTheOdometry) {
  const std::string a = scratch("a.json").string(), b = scratch("b.json").string();
  ASSERT_EQ(run({"import", "carmen", "--in", kSamples + "csail-sample.log", "--out", a, "--ring", "pioneer",
                 "--odometry", "perfect"})
                .code,
            0);
  const SonarLog l = read_log(a);
  EXPECT_EQ(l.sensors.size(), 6u);  // the pioneer's +-10, +-30, +-50 degree sonars
  const Pose2 d_odom = l.frames[0].odom.inverse().compose(l.frames[5].odom);
  const Pose2 d_true = l.frames[0].truth->inverse().compose(*l.frames[5].truth);
  EXPECT_NEAR(d_odom.x, d_true.x, 1e-6);
  EXPECT_NEAR(d_odom.theta, d_true.theta, 1e-6);
  ASSERT_EQ(run({"import", "carmen", "--in", kSamples + "csail-sample.log", "--out", b, "--every", "3"}).code, 0);
  EXPECT_EQ(read_log(b).frames.size(), 4u);
}

TEST(ImportCarmenCli, BadInputAndUsage) {
  const std::string out = scratch("never-log.json").string();
  expect_failure(run({"import"}), 2, "carmen");
  expect_failure(run({"import", "rosbag", "--in", "x"}), 2, "rosbag");
  expect_failure(run({"import", "carmen", "--out", out}), 2, "--in");
  expect_failure(run({"import", "carmen", "--in", kSamples + "csail-sample.log", "--out", out, "--ring", "r2d2"}), 2,
                 "r2d2");
  expect_failure(
      run({"import", "carmen", "--in", kSamples + "csail-sample.log", "--out", out, "--plane-beta-deg", "0"}), 2,
      "cone");
  expect_failure(run({"import", "carmen", "--in", kSamples + "csail-sample.log", "--out", out, "--offset", "99"}), 2,
                 "--offset");
  expect_failure(run({"import", "carmen", "--in", scratch("nowhere.log.gz").string(), "--out", out}), 1,
                 "nowhere.log.gz");
  EXPECT_FALSE(fs::exists(out));
}

TEST(RealDataCli, HelpListsTheOptions) {
  const ProcessOutcome e = run({"map", "extract", "--help"});
  ASSERT_EQ(e.code, 0) << e;
  for (const char* o :
       {"--carmen", "--log", "--out", "--svg", "--every", "--max-range", "--min-scans", "--fit-distance"})
    EXPECT_NE(e.out.find(o), std::string::npos) << o;
  const ProcessOutcome i = run({"import", "carmen", "--help"});
  ASSERT_EQ(i.code, 0) << i;
  for (const char* o : {"--in", "--out", "--ring", "--seed", "--odometry", "--plane-beta-deg", "--view-beta-deg"})
    EXPECT_NE(i.out.find(o), std::string::npos) << o;
  const ProcessOutcome m = run({"map", "--help"});
  EXPECT_NE(m.out.find("extract"), std::string::npos) << m;
  const ProcessOutcome top = run({"--help"});
  EXPECT_NE(top.out.find("import"), std::string::npos) << top;
}

}  // namespace
}  // namespace echoloc
