// `echoloc batch --manifest` in one process: each job's lines in DIR/<name>.jsonl, the same
// bytes (times masked) as `batch --map --log` writes for it; a job the CLI cannot run (a window
// longer than its log) names the manifest and the job, and writes nothing; the option mixes
// that make no sense are usage errors. The outcome codec evaluate sends between ranks.
#include <filesystem>
#include <string>
#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/outcome_codec.h"
#include "geometry/errors.h"
#include "support/masked.h"
#include "support/subprocess.h"

namespace echoloc {
namespace {

namespace fs = std::filesystem;
const std::string kBinary = ECHOLOC_BINARY;
const std::string kData = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data";
constexpr auto kTimeout = std::chrono::seconds(60);

testing::ProcessOutcome echoloc(const std::vector<std::string>& args) {
  return testing::run_process(kBinary, args, kTimeout);
}

std::string masked(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return testing::without_elapsed(s.str());
}

class ManifestCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "echoloc-manifest-test-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& jobs) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << R"({"format": "echoloc-manifest/1", "jobs": [)" << jobs << "]}";
    return path;
  }
  std::string dir_;
};

TEST_F(ManifestCli, WritesEachJobAsBatchWould) {
  const std::string map = kData + "/good-map.json", log = kData + "/good-log.json";
  const std::string m = write("m.json", R"({"name": "scans", "map": ")" + map + R"(", "log": ")" + log +
                                            R"("}, {"name": "pairs", "map": ")" + map + R"(", "log": ")" + log +
                                            R"(", "window": 2, "stride": 1})");
  const auto r = echoloc({"batch", "--manifest", m, "--out", dir_ + "/out"});
  ASSERT_TRUE(r.exited && r.code == 0) << r;
  const auto scans = echoloc({"batch", "--map", map, "--log", log, "--out", dir_ + "/scans.jsonl"});
  const auto pairs = echoloc({"batch", "--map", map, "--log", log, "--window", "2", "--out", dir_ + "/pairs.jsonl"});
  ASSERT_TRUE(scans.code == 0 && pairs.code == 0) << scans << pairs;
  EXPECT_EQ(masked(dir_ + "/out/scans.jsonl"), masked(dir_ + "/scans.jsonl"));
  EXPECT_EQ(masked(dir_ + "/out/pairs.jsonl"), masked(dir_ + "/pairs.jsonl"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ + "/out"), fs::directory_iterator{}), 2);
}

TEST_F(ManifestCli, AJobItCannotRunNamesTheManifestAndJobAndWritesNothing) {
  const std::string m = write("m.json", R"({"name": "a", "map": "../good-map.json", "log": "good-log.json"},
      {"name": "b", "map": ")" + kData + R"(/good-map.json", "log": ")" +
                                            kData + R"(/good-log.json", "window": 4})");
  fs::create_directories(dir_ + "/x");
  const std::string moved = dir_ + "/x/m.json";
  fs::rename(m, moved);  // relative paths from the manifest's folder: dir_/x/../good-map.json is absent
  auto r = echoloc({"batch", "--manifest", moved, "--out", dir_ + "/out"});
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_EQ(r.err, "echoloc: " + moved + ": job 0: \"map\" '../good-map.json': no such file\n");
  const std::string n = write("n.json", R"({"name": "b", "map": ")" + kData + R"(/good-map.json", "log": ")" + kData +
                                            R"(/good-log.json", "window": 4})");
  r = echoloc({"batch", "--manifest", n, "--out", dir_ + "/out"});
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_EQ(r.err, "echoloc: " + n + ": job 0: window 4 exceeds the log's 3 frames\n");
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

TEST_F(ManifestCli, OptionsThatDoNotGoWithAManifestAreUsageErrors) {
  const std::string m = write(
      "m.json", R"({"name": "a", "map": ")" + kData + R"(/good-map.json", "log": ")" + kData + R"(/good-log.json"})");
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--out", dir_ + "/o", "--map", kData + "/good-map.json"},
        std::vector<std::string>{"--out", dir_ + "/o", "--window", "2"}, std::vector<std::string>{}}) {
    std::vector<std::string> args = {"batch", "--manifest", m};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = echoloc(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r;
  }
}

TEST_F(ManifestCli, BatchIntoAFolderFailsBeforeAnyWork) {
  const auto r =
      echoloc({"batch", "--map", kData + "/good-map.json", "--log", kData + "/good-log.json", "--out", dir_});
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_EQ(r.err, "echoloc: " + dir_ + ": cannot open for writing: is a directory\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 0) << "no partial file";
}

TEST(OutcomeCodec, RoundTripsSeededOutcomesBitForBit) {
  std::mt19937 rng(30);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (int trial = 0; trial < 50; ++trial) {
    SegmentOutcome o;
    o.first = int(rng() % 100), o.last = o.first + int(rng() % 50), o.solutions = int(rng() % 5);
    o.correct_rank = int(rng() % 3), o.position_error = u(rng), o.heading_error = std::nan("");
    o.elapsed_ms = u(rng), o.cpu_ms = u(rng), o.complete = rng() % 2;
    o.one_place = rng() % 2, o.one_place_wrong = rng() % 2;
    o.result.complete = rng() % 2;
    o.result.ambiguous = rng() % 2;
    o.result.stats = {(long long)rng(), (long long)rng(), (long long)rng(), (long long)rng(), (long long)rng()};
    for (int s = 0; s < o.solutions; ++s) {
      Solution sol{{u(rng), u(rng), u(rng)}, int(rng() % 200), u(rng), int(rng() % 4), {}, {}};
      for (int k = int(rng() % 30); k > 0; --k) sol.assignment.push_back({int(rng() % 500), int(rng() % 90), u(rng)});
      for (int k = int(rng() % 4); k > 0; --k) sol.trajectory.push_back({{u(rng), u(rng), u(rng)}, u(rng)});
      o.result.solutions.push_back(sol);
    }
    const std::string bytes = encode_outcome(o);
    EXPECT_EQ(encode_outcome(decode_outcome(bytes)), bytes);
    const SegmentOutcome d = decode_outcome(bytes);
    EXPECT_EQ(d.first, o.first);
    EXPECT_EQ(d.elapsed_ms, o.elapsed_ms);
    EXPECT_EQ(d.result.ambiguous, o.result.ambiguous);
    EXPECT_EQ(d.one_place, o.one_place);
    EXPECT_EQ(d.one_place_wrong, o.one_place_wrong);
    ASSERT_EQ(d.result.solutions.size(), o.result.solutions.size());
    for (std::size_t s = 0; s < d.result.solutions.size(); ++s) {
      EXPECT_EQ(d.result.solutions[s].pose.theta, o.result.solutions[s].pose.theta);
      EXPECT_EQ(d.result.solutions[s].assignment.size(), o.result.solutions[s].assignment.size());
      ASSERT_EQ(d.result.solutions[s].trajectory.size(), o.result.solutions[s].trajectory.size());
      for (std::size_t k = 0; k < d.result.solutions[s].trajectory.size(); ++k)
        EXPECT_EQ(d.result.solutions[s].trajectory[k].travelled, o.result.solutions[s].trajectory[k].travelled);
    }
    EXPECT_THROW(decode_outcome(bytes.substr(0, bytes.size() - 1)), Error);
    EXPECT_THROW(decode_outcome(bytes + "x"), Error);
  }
}

}  // namespace
}  // namespace echoloc
