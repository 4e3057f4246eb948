// `echoloc evaluate --frames A:B`: only the segments within frames A..B are scored (a later
// visit: the second half of a log), by the search and by the baseline alike; a range the log
// does not hold, or shorter than a window, is a usage error of one line.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/in_process.h"

namespace echoloc {
namespace {

const std::string kRoot = ECHOLOC_SOURCE_DIR;

testing::CliRun evaluate(const std::vector<std::string>& more) {
  std::vector<std::string> args{"evaluate",
                                "--map",
                                kRoot + "/maps/environments/museum.json",
                                "--log",
                                kRoot + "/data/datasets/museum-drive.json",
                                "--window",
                                "10",
                                "--stride",
                                "20",
                                "--json"};
  args.insert(args.end(), more.begin(), more.end());
  return testing::run_in_process(args);
}

TEST(EvaluateCli, ScoresOnlyTheSegmentsWithinItsFrames) {
  for (const char* method : {"search", "mcl"}) {
    const testing::CliRun r = evaluate({"--frames", "66:131", "--method", method, "--particles", "500"});
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["segments"], 3) << method;  // ending at 75, 95, 115 (135 is past the log's 132)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(j["per_segment"][k]["first"], 66 + 20 * k) << method;
      EXPECT_EQ(j["per_segment"][k]["last"], 75 + 20 * k) << method;
    }
  }
}

TEST(EvaluateCli, RefusesFramesTheLogDoesNotHoldInOneLine) {
  for (const auto& [frames, message] :
       {std::pair<std::string, std::string>{"100:200", "echoloc: --frames 100:200 exceeds the log's 132 frames\n"},
        {"120:125", "echoloc: --window 10 exceeds the 6 frames evaluated\n"},
        {"9:3", "echoloc: bad option: frames '9:3': the first frame comes after the last\n"}}) {
    const testing::CliRun r = evaluate({"--frames", frames});
    EXPECT_NE(r.code, 0) << frames;
    EXPECT_EQ(r.err, message) << frames;
    EXPECT_EQ(r.out, "") << frames;
  }
}

}  // namespace
}  // namespace echoloc
