// `echoloc track` and `echoloc evaluate --track [--method search|mcl|both]` (cli/track_command.cc):
// one JSON line per frame in the shape of ../FORMATS.md's Track, the score's keys, Monte Carlo
// localization over the same drive beside the tracker, and bad options.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/in_process.h"
#include "support/scratch.h"

namespace echoloc {
namespace {

using testing::CliRun;
CliRun run(std::vector<std::string> args) { return testing::run_in_process(std::move(args)); }

const std::string kRoot = ECHOLOC_SOURCE_DIR;
const std::string kMap = kRoot + "/maps/environments/museum.json";
const std::string kLog = kRoot + "/data/datasets/museum-drive.json";

std::vector<nlohmann::json> lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(TrackCli, WritesOneLinePerFrameWithItsStatusPoseAndSigma) {
  const CliRun r = run({"track", "--map", kMap, "--log", kLog, "--frames", "10:49", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> frames = lines(r.out);
  ASSERT_EQ(frames.size(), 40u);
  int locked = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const nlohmann::json& f = frames[k];
    EXPECT_EQ(f["frame"], 10 + static_cast<int>(k));
    const std::string status = f["status"];
    EXPECT_TRUE(status == "locked" || status == "ambiguous" || status == "lost") << status;
    EXPECT_EQ(f.contains("sigma"), status == "locked") << f.dump();
    if (status != "lost") {
      EXPECT_TRUE(f.contains("x") && f.contains("y") && f.contains("theta")) << f.dump();
    }
    locked += status == "locked";
  }
  EXPECT_GT(locked, 30);  // a simulated drive locks within a few metres
  // --out writes the same lines to a file.
  const std::string path = (echoloc::testing::scratch_dir("track-cli") / "museum track.jsonl").string();
  ASSERT_EQ(run({"track", "--map", kMap, "--log", kLog, "--frames", "10:49", "--quiet", "--out", path}).code, 0);
  std::ifstream file(path);
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, r.out);
}

TEST(TrackCli, EvaluatePrintsTheTrackersScoreAndWithBothTheFiltersBeside) {
  const std::vector<std::string> base{"evaluate", "--track",  "--map", kMap,      "--log",
                                      kLog,       "--frames", "0:59",  "--quiet", "--json"};
  CliRun r = run(base);
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "track");
  EXPECT_EQ(j["frames"], 60);
  EXPECT_EQ(j["false_locks"], 0);
  for (const char* key : {"coverage", "within_0.10m_5deg", "within_0.25m_10deg", "metres_before_lock", "cpu_ms"})
    EXPECT_TRUE(j.contains(key)) << key;
  std::vector<std::string> both = base;
  both.insert(both.end(), {"--method", "both", "--particles", "2000"});
  r = run(both);
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "both");
  EXPECT_EQ(j["track"]["method"], "track");
  EXPECT_EQ(j["mcl"]["method"], "mcl");
  EXPECT_EQ(j["mcl"]["frames"], 60);
  EXPECT_EQ(j["mcl"]["searches"], 0);
  EXPECT_NEAR(j["cpu_ratio"].get<double>(), j["mcl"]["cpu_ms"].get<double>() / j["track"]["cpu_ms"].get<double>(),
              1e-9);
  std::vector<std::string> table(base.begin(), base.end() - 1);  // no --json
  table.insert(table.end(), {"--method", "both", "--particles", "2000"});
  r = run(table);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(whole drive, tracked)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(whole drive, Monte Carlo localization)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("MCL / tracker CPU: "), std::string::npos) << r.out;
}

TEST(TrackCli, BadMethodFramesOrFilterOptionsAreUsageErrors) {
  const std::vector<std::string> base{"evaluate", "--track", "--map", kMap, "--log", kLog, "--quiet"};
  const auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> a = base;
    a.insert(a.end(), more.begin(), more.end());
    return run(a);
  };
  CliRun r = with({"--method", "amcl"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--method must be search, mcl or both"), std::string::npos) << r.err;
  r = with({"--method", "mcl", "--particles", "0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("particles"), std::string::npos) << r.err;
  r = with({"--frames", "100:9999"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("exceeds the log's 132 frames"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

}  // namespace
}  // namespace echoloc
