// `echoloc evaluate --method mcl|both` (cli/mcl_evaluate.cc): the Monte Carlo localization
// baseline scored like the search, its JSON keys, the side-by-side report, bad options; and
// `--frames A:B`, the segments within a range of frames only (a later visit's second half), for
// the search and the baseline alike.
#include <algorithm>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/in_process.h"

namespace echoloc {
namespace {

using testing::CliRun;
CliRun run(std::vector<std::string> args) { return testing::run_in_process(std::move(args)); }

const std::string kRoot = ECHOLOC_SOURCE_DIR;
const std::vector<std::string> kMuseum{"evaluate",
                                       "--map",
                                       kRoot + "/maps/environments/museum.json",
                                       "--log",
                                       kRoot + "/data/datasets/museum-drive.json",
                                       "--window",
                                       "10",
                                       "--stride",
                                       "40"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

TEST(EvaluateMcl, ScoresTheFilterWithItsKeysAndIsReproducible) {
  const CliRun r = run(with(kMuseum, {"--method", "mcl", "--particles", "2000", "--json"}));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "mcl");
  EXPECT_EQ(j["particles"], 2000);
  EXPECT_EQ(j["kld"], false);
  EXPECT_EQ(j["segments"], 4);  // frames 9, 49, 89, 129 of 132
  EXPECT_EQ(j["particle_updates"], 4 * 10 * 2000);
  EXPECT_GT(j["table_bytes"].get<double>(), 0.0);
  EXPECT_EQ(j["per_segment"].size(), 4u);
  // Seeded: the same solutions again.
  const nlohmann::json again =
      nlohmann::json::parse(run(with(kMuseum, {"--method", "mcl", "--particles", "2000", "--json"})).out);
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(j["per_segment"][k]["position_error"], again["per_segment"][k]["position_error"]);
}

TEST(EvaluateMcl, BothPrintsTheSearchTheFilterAndTheirRatio) {
  const CliRun r = run(with(kMuseum, {"--method", "both", "--particles", "1000", "--json"}));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "both");
  EXPECT_EQ(j["search"]["segments"], 4);
  EXPECT_EQ(j["mcl"]["segments"], 4);
  EXPECT_EQ(j["mcl"]["particles"], 1000);
  EXPECT_FALSE(j["search"].contains("method"));
  // Per-map precomputation of both, beside their CPU time rather than in it.
  EXPECT_GT(j["search"]["index_build_ms"].get<double>(), 0.0);
  EXPECT_GT(j["mcl"]["table_build_ms"].get<double>(), 0.0);
  EXPECT_NEAR(j["cpu_ratio"].get<double>(),
              j["mcl"]["total_cpu_ms"].get<double>() / j["search"]["total_cpu_ms"].get<double>(), 1e-9);
  const CliRun table = run(with(kMuseum, {"--method", "both", "--particles", "1000"}));
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_NE(table.out.find("search (Algorithm 1)"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("Monte Carlo localization"), std::string::npos);
  EXPECT_NE(table.out.find("CPU ratio (mcl / search)"), std::string::npos);
  EXPECT_NE(table.out.find("particle updates"), std::string::npos);
  EXPECT_NE(table.out.find("pairing index            built in"), std::string::npos);
}

TEST(EvaluateMcl, DefaultMethodOutputHasNoMclKeys) {
  const CliRun r = run({"evaluate", "--map", kRoot + "/maps/environments/museum.json", "--log",
                        kRoot + "/data/datasets/museum-drive.json", "--stride", "60", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.contains("method"));
  EXPECT_FALSE(j.contains("particles"));
  EXPECT_TRUE(j.contains("top1"));
  EXPECT_GT(j["index_build_ms"].get<double>(), 0.0);  // the search's index, built before the clock
}

TEST(EvaluateMcl, BadMethodOrFilterOptionsAreUsageErrors) {
  CliRun r = run(with(kMuseum, {"--method", "amcl"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--method must be search, mcl or both"), std::string::npos) << r.err;
  r = run(with(kMuseum, {"--method", "mcl", "--particles", "0"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("particles"), std::string::npos) << r.err;
  r = run(with(kMuseum, {"--method", "mcl", "--mcl-z-hit", "0.9"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("sum to 1"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(EvaluateFrames, ScoresOnlyTheSegmentsWithinItsFrames) {
  for (const char* method : {"search", "mcl"}) {
    const CliRun r = run(with(kMuseum, {"--frames", "66:131", "--method", method, "--particles", "500", "--json"}));
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["segments"], 2) << method;  // ending at 75 and 115 (155 is past the log's 132)
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(j["per_segment"][k]["first"], 66 + 40 * k) << method;
      EXPECT_EQ(j["per_segment"][k]["last"], 75 + 40 * k) << method;
    }
  }
}

TEST(EvaluateFrames, RefusesFramesTheLogDoesNotHoldInOneLine) {
  for (const auto& [frames, message] :
       {std::pair<std::string, std::string>{"100:200", "echoloc: --frames 100:200 exceeds the log's 132 frames\n"},
        {"120:125", "echoloc: --window 10 exceeds the 6 frames evaluated\n"},
        {"9:3", "echoloc: bad option: frames '9:3': the first frame comes after the last\n"}}) {
    const CliRun r = run(with(kMuseum, {"--frames", frames, "--json"}));
    EXPECT_NE(r.code, 0) << frames;
    EXPECT_EQ(r.err, message) << frames;
    EXPECT_EQ(r.out, "") << frames;
  }
}

}  // namespace
}  // namespace echoloc
