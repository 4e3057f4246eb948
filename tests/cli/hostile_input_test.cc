// End-to-end tests of the `echoloc` CLI on inputs too large or too deep to hold, made at test
// time (never committed): a 200 MB map and log (sparse files), an endless stream (/dev/zero),
// JSON nested a million levels deep, more features than a map may have. Each must fail with one
// line on stderr naming the file and the problem, exit status 1, and bounded peak memory: the
// child's max RSS at most a stated allowance above the same binary's RSS when it refuses a tiny bad
// file in the same run (the baseline: the program itself, and under ASan its shadow memory, which
// alone is about 95 MB). A reader must refuse such input, not load it.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "support/scratch.h"
#include "support/subprocess.h"

namespace {

namespace fs = std::filesystem;
using echoloc::testing::ProcessOutcome;

const std::string kData = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data";
const std::string kGoodMap = kData + "/good-map.json";
const std::string kGoodLog = kData + "/good-log.json";

// The scratch directory of this test process (tests/support/scratch.h; its name has a space).
const fs::path& scratch() { return echoloc::testing::scratch_dir("hostile"); }

// A file of `bytes` bytes that takes no disk space (a hole; reads as zeros).
fs::path sparse_file(const std::string& name, std::uintmax_t bytes) {
  const fs::path path = scratch() / name;
  std::ofstream(path).put('{');
  fs::resize_file(path, bytes);
  return path;
}

fs::path text_file(const std::string& name, const std::string& text) {
  const fs::path path = scratch() / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

ProcessOutcome relocate(const std::string& map, const std::string& log) {
  return echoloc::testing::run_process(ECHOLOC_BINARY, {"relocate", "--map", map, "--log", log, "--frame", "0"},
                                       std::chrono::seconds(60));
}

// Peak memory (MB) of the binary refusing a tiny log that is not JSON: what any run costs.
double baseline_rss_mb() {
  static const double mb = [] {
    const fs::path log = text_file("tiny log.json", "not json");
    const ProcessOutcome r = relocate(kGoodMap, log.string());
    EXPECT_EQ(r.code, 1) << r;
    std::printf("[ measured ] baseline (a tiny bad log): max RSS %.1f MB\n", r.max_rss_kb / 1024.0);
    return r.max_rss_kb / 1024.0;
  }();
  return mb;
}

// One line on stderr "...<path>: <problem>...", status 1, nothing on stdout, and a peak memory at
// most `allowance_mb` above the baseline.
void expect_rejected(const ProcessOutcome& r, const std::string& path, const std::string& problem,
                     double allowance_mb) {
  const double base = baseline_rss_mb();
  std::printf("[ measured ] %s: %.0f ms, max RSS %.1f MB (baseline %.1f MB)\n", fs::path(path).filename().c_str(),
              r.wall_ms, r.max_rss_kb / 1024.0, base);
  EXPECT_FALSE(r.timed_out) << r;
  ASSERT_TRUE(r.exited) << r;
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_EQ(r.out, "") << r;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr must be one line\n" << r;
  EXPECT_NE(r.err.find(path + ": "), std::string::npos) << "the message must name the file\n" << r;
  EXPECT_NE(r.err.find(problem), std::string::npos) << "expected '" << problem << "'\n" << r;
  EXPECT_LE(r.max_rss_kb / 1024.0, base + allowance_mb) << "the reader held too much of the input\n" << r;
}

constexpr std::uintmax_t k200MB = 200u << 20;

TEST(HostileInput, AMapOverTheSizeLimitIsRefusedUnread) {
  const fs::path map = sparse_file("huge map.json", k200MB);
  expect_rejected(relocate(map.string(), kGoodLog), map.string(), "bytes, larger than the limit of", 50.0);
}

TEST(HostileInput, ALogOverTheSizeLimitIsRefusedUnread) {
  const fs::path log = sparse_file("huge log.json", k200MB);
  expect_rejected(relocate(kGoodMap, log.string()), log.string(), "bytes, larger than the limit of", 50.0);
}

// A stream of unknown size is read up to the limit (64 MiB), not to its end.
TEST(HostileInput, EndlessStreamIsCutAtTheLimit) {
  if (!fs::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  expect_rejected(relocate("/dev/zero", kGoodLog), "/dev/zero", "larger than the limit of", 300.0);
  expect_rejected(relocate(kGoodMap, "/dev/zero"), "/dev/zero", "larger than the limit of", 300.0);
}

TEST(HostileInput, MillionLevelsOfNestingStopAtTheDepthLimit) {
  const std::string deep = std::string(1000000, '[') + std::string(1000000, ']');
  const fs::path map = text_file("deep map.json", "{\"format\": \"echoloc-map/1\", \"features\": " + deep + "}");
  expect_rejected(relocate(map.string(), kGoodLog), map.string(), "JSON nested deeper than 64 levels", 50.0);
  const fs::path log = text_file("deep log.json", "{\"format\": \"echoloc-log/1\", \"frames\": [" + deep + "]}");
  expect_rejected(relocate(kGoodMap, log.string()), log.string(), "frame 0: JSON nested deeper than 64 levels", 50.0);
}

TEST(HostileInput, MoreFeaturesThanTheLimit) {
  std::string text = "{\"format\": \"echoloc-map/1\", \"features\": [";
  for (int k = 0; k <= 200000; ++k) text += std::string(k ? "," : "") + "{\"type\":\"corner\",\"p\":[1,2]}";
  const fs::path map = text_file("crowded map.json", text + "]}");
  expect_rejected(relocate(map.string(), kGoodLog), map.string(), "200001 features, more than the limit of 200000",
                  300.0);
}

}  // namespace
