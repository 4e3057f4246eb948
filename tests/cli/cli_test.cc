// End-to-end tests of the `echoloc` executable (the command line of docs/FORMATS.md):
// every malformed input of tests/data/bad/ (read from its README table, so new fixtures are
// covered automatically), bad options and usage, --help, and good runs. The binary runs as a
// subprocess (posix_spawn, no shell) with stdout and stderr captured to files and a timeout.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "maps/feature_map.h"
#include "support/bad_inputs.h"
#include "support/scratch.h"
#include "support/subprocess.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kBinary = ECHOLOC_BINARY;
const std::string kSource = ECHOLOC_SOURCE_DIR;
const std::string kData = kSource + "/tests/data";
const std::string kBad = kData + "/bad";
const std::string kGoodMap = kData + "/good-map.json";
const std::string kGoodLog = kData + "/good-log.json";  // 3 frames, 2 sensors

constexpr auto kTimeout = std::chrono::seconds(30);

// The scratch directory of this test process (tests/support/scratch.h; its name has a space).
const fs::path& scratch() { return echoloc::testing::scratch_dir("cli test"); }

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

using Outcome = echoloc::testing::ProcessOutcome;

// Runs `echoloc args...` (tests/support/subprocess.h); stdout goes to `stdout_path` if given
// (then Outcome::out is empty), else it is captured. Kills the child after kTimeout.
Outcome run_echoloc(const std::vector<std::string>& args, const std::string& stdout_path = "") {
  return echoloc::testing::run_process(kBinary, args, kTimeout, stdout_path);
}

// A failure as FORMATS.md requires it: a normal non-zero exit (no signal, no hang), nothing on
// stdout, exactly one non-empty line on stderr.
void expect_one_line_failure(const Outcome& r) {
  EXPECT_FALSE(r.timed_out) << r;
  ASSERT_TRUE(r.exited) << r;
  EXPECT_NE(r.code, 0) << r;
  EXPECT_TRUE(r.code == 1 || r.code == 2) << "documented statuses are 1 (input) and 2 (usage)\n" << r;
  EXPECT_EQ(r.out, "") << r;
  ASSERT_FALSE(r.err.empty()) << r;
  EXPECT_EQ(r.err.back(), '\n') << r;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr must be one line\n" << r;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r;
  EXPECT_GT(r.err.size(), 1u) << r;
}

void expect_success(const Outcome& r) {
  EXPECT_FALSE(r.timed_out) << r;
  ASSERT_TRUE(r.exited) << r;
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.err, "") << r;
}

// ---------------------------------------------------------------------------------------------
// 1. Every malformed fixture.

using BadFixture = echoloc::testing::BadInput;

std::vector<BadFixture> bad_fixtures() { return echoloc::testing::bad_inputs(); }

std::string test_name(const std::string& s) {
  std::string name;
  for (char c : s) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

class CliBadFixture : public ::testing::TestWithParam<BadFixture> {};

// Maps, logs and config files through relocate, results through render (which reads a result
// back).
TEST_P(CliBadFixture, RejectsWithOneLine) {
  const BadFixture& f = GetParam();
  const std::string path = kBad + "/" + f.file;
  ASSERT_TRUE(fs::exists(path)) << path;
  const bool is_map = f.file.rfind("map-", 0) == 0, is_result = f.file.rfind("result-", 0) == 0;
  const bool is_config = f.file.rfind("config-", 0) == 0;
  const bool is_grid = f.file.rfind("grid-", 0) == 0;          // map_server grids through map extract --grid
  const bool is_sensor = f.file.rfind("sensor-", 0) == 0;      // sensor models through relocate --sensor-model
  const bool is_manifest = f.file.rfind("manifest-", 0) == 0;  // batch --manifest
  ASSERT_TRUE(is_map || is_result || is_config || is_grid || is_sensor || is_manifest || f.file.rfind("log-", 0) == 0)
      << f.file;
  std::vector<std::string> args =
      is_grid
          ? std::vector<std::string>{"map", "extract", "--grid", path, "--out", (scratch() / "bad grid.json").string()}
      : is_result ? std::vector<std::string>{"render",
                                             "--map",
                                             kGoodMap,
                                             "--result",
                                             path,
                                             "--out",
                                             (scratch() / "bad result.svg").string()}
                  : std::vector<std::string>{"relocate",
                                             "--map",
                                             is_map ? path : kGoodMap,
                                             "--log",
                                             is_map || is_config || is_sensor ? kGoodLog : path,
                                             "--frame",
                                             "0"};
  if (is_config) args.insert(args.end(), {"--config", path});
  if (is_sensor) args.insert(args.end(), {"--sensor-model", path});
  if (is_manifest) args = {"batch", "--manifest", path, "--out", (scratch() / "bad manifest out").string()};
  const Outcome r = run_echoloc(args);
  expect_one_line_failure(r);
  EXPECT_EQ(r.code, 1) << "bad input is status 1 (cli/cli.h)\n" << r;
  const std::string prefix = path + ": " + (f.where == "-" ? "" : f.where + ": ");
  const std::size_t at = r.err.find(prefix);
  ASSERT_NE(at, std::string::npos) << "expected '" << prefix << "'\n" << r;
  EXPECT_NE(r.err.find(f.problem, at + prefix.size()), std::string::npos)
      << "expected '" << f.problem << "' after the path\n"
      << r;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, CliBadFixture, ::testing::ValuesIn(bad_fixtures()),
                         [](const ::testing::TestParamInfo<BadFixture>& info) { return test_name(info.param.file); });

TEST(CliBadFixtures, TableCoversEveryFile) {
  EXPECT_GE(bad_fixtures().size(), 50u);
  echoloc::testing::expect_table_covers_every_file();
}

TEST(CliBadFixtures, PathWithSpacesIsReportedWhole) {
  const fs::path dir = scratch() / "with space";
  fs::create_directories(dir);
  const fs::path bad = dir / "map zero radius.json";
  fs::copy_file(kBad + "/map-zero-radius.json", bad, fs::copy_options::overwrite_existing);
  const Outcome r = run_echoloc({"relocate", "--map", bad.string(), "--log", kGoodLog, "--frame", "0"});
  expect_one_line_failure(r);
  EXPECT_NE(r.err.find(bad.string() + ": feature 2: "), std::string::npos) << r;
}

// ---------------------------------------------------------------------------------------------
// 2. Bad options and usage. "@TMP@" in an argument is replaced by the scratch directory.

struct UsageCase {
  std::string name;
  std::vector<std::string> args;
  std::string expect;  // substring of the stderr line ("@TMP@" replaced too)
};

std::ostream& operator<<(std::ostream& os, const UsageCase& c) { return os << c.name; }

std::vector<std::string> relocate_args(std::vector<std::string> extra) {
  std::vector<std::string> a{"relocate", "--map", kGoodMap, "--log", kGoodLog};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> batch_args(std::vector<std::string> extra) {
  std::vector<std::string> a{"batch", "--map", kGoodMap, "--log", kGoodLog};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<UsageCase> usage_cases() {
  const std::string empty_map = kBad + "/map-empty-features.json";
  const std::string missing = kData + "/no such file.json";
  return {
      {"NoCommand", {}, "command"},
      {"UnknownCommand", {"frobnicate"}, "frobnicate"},
      {"UnknownOption", relocate_args({"--frame", "0", "--no-such-option"}), "--no-such-option"},
      {"StrayPositionalArgument", relocate_args({"--frame", "0", "stray"}), "positional"},
      {"RepeatedOption", relocate_args({"--frame", "0", "--map", kGoodMap}), "--map"},
      {"MissingMap", {"relocate", "--log", kGoodLog, "--frame", "0"}, "--map"},
      {"MissingLog", {"relocate", "--map", kGoodMap, "--frame", "0"}, "--log"},
      {"RelocateNoOptions", {"relocate"}, "--frame"},
      {"BothFrameAndFrames", relocate_args({"--frame", "0", "--frames", "0:1"}), "--frame"},
      {"NeitherFrameNorFrames", relocate_args({}), "--frame"},
      {"FrameOutOfRange", relocate_args({"--frame", "99"}), "99"},
      {"FramesOutOfRange", relocate_args({"--frames", "0:99"}), "99"},
      {"FrameNegative", relocate_args({"--frame", "-1"}), "--frame"},
      {"FrameNotANumber", relocate_args({"--frame", "abc"}), "abc"},
      {"FrameTooLarge", relocate_args({"--frame", "99999999999"}), "99999999999"},
      {"FrameWithoutValue", relocate_args({"--frame"}), "--frame"},
      {"FramesReversed", relocate_args({"--frames", "5:2"}), "5:2"},
      {"FramesNotNumbers", relocate_args({"--frames", "abc"}), "abc"},
      {"FramesNegative", relocate_args({"--frames", "-1:2"}), "-1:2"},
      {"BadSegmentMethod", relocate_args({"--frames", "0:2", "--segment-method", "magic"}), "--segment-method"},
      {"NegativeThreads", relocate_args({"--frame", "0", "--threads", "-1"}), "threads"},
      {"SearchBelowAboveOne", relocate_args({"--frames", "0:2", "--search-below", "2"}), "search_below"},
      {"SearchMarginNegative", relocate_args({"--frames", "0:2", "--search-margin-sigmas", "-1"}),
       "search_margin_sigmas"},
      {"SearchBelowNaN", relocate_args({"--frames", "0:2", "--search-below", "nan"}), "search_below"},
      {"LocalMapNoFrames", {"local-map", "--log", kGoodLog, "--out", "@TMP@/l.json"}, "--frames"},
      {"LocalMapFramesOutOfRange", {"local-map", "--log", kGoodLog, "--frames", "0:99", "--out", "@TMP@/l.json"}, "99"},
      {"LocalMapBadSupport",
       {"local-map", "--log", kGoodLog, "--frames", "0:2", "--min-support", "2", "--out", "@TMP@/l.json"},
       "min_support"},
      {"FramesTrailingGarbage", relocate_args({"--frames", "0:2x"}), "0:2x"},
      {"RangeToleranceNegative", relocate_args({"--frame", "0", "--range-tolerance", "-1"}), "range_tolerance"},
      {"BetaTooLarge", relocate_args({"--frame", "0", "--beta-deg", "400"}), "beta"},
      {"BetaNaN", relocate_args({"--frame", "0", "--beta-deg", "nan"}), "beta"},
      {"MinMatchesOne", relocate_args({"--frame", "0", "--min-matches", "1"}), "min_matches"},
      {"LossUnknown", relocate_args({"--frame", "0", "--loss", "bogus"}), "bogus"},
      {"MaxRangeNaN", relocate_args({"--frame", "0", "--max-range", "NaN"}), "max_range"},
      {"MaxRangeLowerNan", relocate_args({"--frame", "0", "--max-range", "nan"}), "max_range"},
      {"MaxRangeInf", relocate_args({"--frame", "0", "--max-range", "inf"}), "max_range"},
      {"MinRangeNegative", relocate_args({"--frame", "0", "--min-range", "-1"}), "min_range"},
      {"RefineRoundsZero", relocate_args({"--frame", "0", "--refine-rounds", "0"}), "refine_rounds"},
      {"DeadlineNegative", relocate_args({"--frame", "0", "--deadline-ms", "-5"}), "deadline_ms"},
      {"MaxSolutionsNegative", relocate_args({"--frame", "0", "--max-solutions", "-1"}), "max_solutions"},
      {"DeadlineNaN", relocate_args({"--frame", "0", "--deadline-ms", "nan"}), "deadline_ms"},
      {"DeadlineInfinite", relocate_args({"--frame", "0", "--deadline-ms", "inf"}), "deadline_ms"},
      {"DeadlineNotANumber", relocate_args({"--frame", "0", "--deadline-ms", "soon"}), "soon"},
      {"GateSigmasZero", relocate_args({"--frame", "0", "--gate-sigmas", "0"}), "gate_sigmas"},
      {"MaxRangeAbsurd", relocate_args({"--frame", "0", "--max-range", "5000"}), "max_range"},
      {"MinRangeAboveMaxRange", relocate_args({"--frame", "0", "--min-range", "20"}), "max_range"},
      {"MinMatchesOverflow", relocate_args({"--frame", "0", "--min-matches", "99999999999"}), "99999999999"},
      {"FrameEmpty", relocate_args({"--frame", ""}), "--frame"},
      {"FramesEmptyEnd", relocate_args({"--frames", "0:"}), "0:"},
      {"FramesEmptyStart", relocate_args({"--frames", ":2"}), ":2"},
      {"FramesTwoColons", relocate_args({"--frames", "0:1:2"}), "0:1:2"},
      {"FramesLastOutOfRange", relocate_args({"--frames", "1:3"}), "3"},
      {"MissingMapFile", {"relocate", "--map", missing, "--log", kGoodLog, "--frame", "0"}, missing},
      {"MissingLogFile", {"relocate", "--map", kGoodMap, "--log", missing, "--frame", "0"}, missing},
      {"MapIsADirectory", {"relocate", "--map", kData, "--log", kGoodLog, "--frame", "0"}, kData},
      {"BatchWindowZero", batch_args({"--window", "0"}), "--window"},
      {"BatchWindowNegative", batch_args({"--window", "-3"}), "--window"},
      {"BatchStrideZero", batch_args({"--stride", "0"}), "--stride"},
      {"BatchWindowOverflow", batch_args({"--window", "99999999999"}), "--window"},
      {"BatchStrideNotANumber", batch_args({"--stride", "x"}), "--stride"},
      {"BatchWindowLargerThanLog", batch_args({"--window", "4"}), "--window"},
      {"BatchMissingLog", {"batch", "--map", kGoodMap}, "--log"},
      {"BatchLossUnknown", batch_args({"--loss", "bogus"}), "bogus"},
      {"BatchOutInMissingDirectory", batch_args({"--out", "@TMP@/no such dir/out.jsonl"}),
       "@TMP@/no such dir/out.jsonl"},
      {"AlignEmptyFeaturesGlobal",
       {"align", "--map", empty_map, "--local", kGoodMap},
       empty_map + ": \"features\" is empty"},
      {"AlignEmptyFeaturesLocal",
       {"align", "--map", kGoodMap, "--local", empty_map},
       empty_map + ": \"features\" is empty"},
      {"AlignMissingLocal", {"align", "--map", kGoodMap}, "--local"},
      {"AlignMinMatchesOne", {"align", "--map", kGoodMap, "--local", kGoodMap, "--min-matches", "1"}, "min_matches"},
      {"AlignNegativeTolerance",
       {"align", "--map", kGoodMap, "--local", kGoodMap, "--position-tolerance", "-1"},
       "position_tolerance"},
      {"AlignUnknownOption", {"align", "--map", kGoodMap, "--local", kGoodMap, "--frame", "0"}, "--frame"},
      {"MapNoSubcommand", {"map"}, "subcommand"},
      {"MapUnknownSubcommand", {"map", "frobnicate"}, "frobnicate"},
      {"MapDeriveWithoutOut", {"map", "derive", "--map", kGoodMap}, "--out"},
      {"MapDeriveWithoutMap", {"map", "derive", "--out", "@TMP@/derived.json"}, "--map"},
      {"MapDeriveOutInMissingDirectory",
       {"map", "derive", "--map", kGoodMap, "--out", "@TMP@/no such dir/m.json"},
       "@TMP@/no such dir/m.json"},
  };
}

class CliUsage : public ::testing::TestWithParam<UsageCase> {};

TEST_P(CliUsage, FailsWithOneLine) {
  const UsageCase& c = GetParam();
  std::vector<std::string> args;
  for (const std::string& a : c.args) args.push_back(replace_all(a, "@TMP@", scratch().string()));
  const Outcome r = run_echoloc(args);
  expect_one_line_failure(r);
  const std::string expect = replace_all(c.expect, "@TMP@", scratch().string());
  EXPECT_NE(r.err.find(expect), std::string::npos) << "expected '" << expect << "'\n" << r;
}

INSTANTIATE_TEST_SUITE_P(Cases, CliUsage, ::testing::ValuesIn(usage_cases()),
                         [](const ::testing::TestParamInfo<UsageCase>& info) { return info.param.name; });

TEST(CliUsageExtra, AtLeastTwelveCases) { EXPECT_GE(usage_cases().size(), 12u); }

// A rejected batch must not truncate an existing --out file.
TEST(CliUsageExtra, RejectedBatchLeavesOutFileAlone) {
  const fs::path out = scratch() / "keep me.jsonl";
  write_file(out, "previous results\n");
  const Outcome r = run_echoloc(batch_args({"--window", "4", "--out", out.string()}));
  expect_one_line_failure(r);
  EXPECT_EQ(read_file(out), "previous results\n");
}

// A failed write of the result (here: a full disk) is a failure, not a silent success.
TEST(CliUsageExtra, FullStdoutIsAFailure) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::vector<std::vector<std::string>> commands{
      relocate_args({"--frame", "0"}), batch_args({"--out", "-"}), {"align", "--map", kGoodMap, "--local", kGoodMap}};
  for (const auto& args : commands) {
    SCOPED_TRACE(args[0]);
    const Outcome r = run_echoloc(args, "/dev/full");
    expect_one_line_failure(r);
  }
}

// ---------------------------------------------------------------------------------------------
// 3. --help.

void expect_help(const std::vector<std::string>& args, const std::string& usage_prefix,
                 const std::vector<std::string>& mentions) {
  const Outcome r = run_echoloc(args);
  expect_success(r);
  EXPECT_EQ(r.out.rfind("usage: " + usage_prefix, 0), 0u) << r;
  for (const std::string& m : mentions) EXPECT_NE(r.out.find(m), std::string::npos) << "expected '" << m << "'\n" << r;
}

TEST(CliHelp, Relocate) {
  expect_help({"relocate", "--help"}, "echoloc relocate",
              {"--map", "--log", "--frame", "--frames", "--range-tolerance", "--beta-deg", "--min-matches", "--loss",
               "--max-range"});
  expect_help({"relocate", "-h"}, "echoloc relocate", {"--frames"});
}

TEST(CliHelp, Batch) {
  expect_help({"batch", "--help"}, "echoloc batch", {"--map", "--log", "--window", "--stride", "--out"});
}

TEST(CliHelp, Align) { expect_help({"align", "--help"}, "echoloc align", {"--map", "--local", "--min-matches"}); }

TEST(CliHelp, Map) {
  expect_help({"map", "--help"}, "echoloc map", {"derive"});
  expect_help({"map", "derive", "--help"}, "echoloc map derive", {"--map", "--out"});
}

TEST(CliHelp, HelpWinsOverOtherOptions) {
  expect_help({"relocate", "--map", kData + "/no such file.json", "--help"}, "echoloc relocate", {"--frame"});
}

TEST(CliHelp, TopLevelListsCommands) {
  for (const char* flag : {"--help", "-h", "help"}) {
    SCOPED_TRACE(flag);
    expect_help({flag}, "echoloc", {"relocate", "batch", "align", "map"});
  }
}

// ---------------------------------------------------------------------------------------------
// 4. Good runs.

// Parses one JSON object per line of `text`.
std::vector<json> json_lines(const std::string& text) {
  std::vector<json> objects;
  for (const std::string& line : lines_of(text)) {
    json j = json::parse(line, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << "not JSON: " << line;
    EXPECT_TRUE(j.is_object()) << line;
    objects.push_back(std::move(j));
  }
  return objects;
}

void expect_result(const json& j, int first, int last) {
  ASSERT_TRUE(j.is_object()) << j;
  ASSERT_TRUE(j.contains("first") && j["first"].is_number_integer()) << j;
  ASSERT_TRUE(j.contains("last") && j["last"].is_number_integer()) << j;
  EXPECT_EQ(j["first"].get<int>(), first) << j;
  EXPECT_EQ(j["last"].get<int>(), last) << j;
  ASSERT_TRUE(j.contains("solutions") && j["solutions"].is_array()) << j;
  ASSERT_TRUE(j.contains("elapsed_ms") && j["elapsed_ms"].is_number()) << j;
  EXPECT_GE(j["elapsed_ms"].get<double>(), 0.0) << j;
  for (const json& s : j["solutions"]) {
    for (const char* key : {"x", "y", "theta", "rms"})
      EXPECT_TRUE(s.contains(key) && s[key].is_number()) << key << " in " << s;
    EXPECT_TRUE(s.contains("matches") && s["matches"].is_number_integer()) << s;
  }
}

TEST(CliGood, RelocateSingleFrame) {
  const Outcome r = run_echoloc(relocate_args({"--frame", "0"}));
  expect_success(r);
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 1u) << r;
  const std::vector<json> objects = json_lines(r.out);
  ASSERT_EQ(objects.size(), 1u);
  expect_result(objects[0], 0, 0);
}

TEST(CliGood, RelocateFrameRange) {
  const Outcome r = run_echoloc(relocate_args({"--frames", "0:2"}));
  expect_success(r);
  const std::vector<json> objects = json_lines(r.out);
  ASSERT_EQ(objects.size(), 1u) << r;
  expect_result(objects[0], 0, 2);
}

TEST(CliGood, LocalMapWritesAReadableMap) {
  const std::string out = (scratch() / "local map.json").string();
  const std::string drive = std::string(ECHOLOC_SOURCE_DIR) + "/data/datasets/building1-drive.json";
  const Outcome r = run_echoloc({"local-map", "--log", drive, "--frames", "0:39", "--out", out});
  expect_success(r);
  EXPECT_GE(echoloc::read_map(out).features.size(), 10u) << r;
  // Too few returns to fuse anything: an error, not an empty (invalid) map.
  const Outcome few = run_echoloc({"local-map", "--log", kGoodLog, "--frames", "0:2", "--out", out});
  expect_one_line_failure(few);
  EXPECT_NE(few.err.find("no feature"), std::string::npos) << few;
}

TEST(CliGood, RelocateFrameRangeSameForEveryMethodAndThreadCount) {
  const Outcome a = run_echoloc(relocate_args({"--frames", "0:2", "--threads", "1"}));
  const Outcome b = run_echoloc(relocate_args({"--frames", "0:2", "--threads", "4"}));
  const Outcome c = run_echoloc(relocate_args({"--frames", "0:2", "--segment-method", "search"}));
  for (const Outcome* r : {&a, &b, &c}) expect_success(*r);
  json ja = json_lines(a.out).at(0), jb = json_lines(b.out).at(0);
  ja.erase("elapsed_ms");
  jb.erase("elapsed_ms");
  EXPECT_EQ(ja, jb);
  expect_result(json_lines(c.out).at(0), 0, 2);
}

TEST(CliGood, RelocateFromPathsWithSpaces) {
  const fs::path dir = scratch() / "good files";
  fs::create_directories(dir);
  fs::copy_file(kGoodMap, dir / "the map.json", fs::copy_options::overwrite_existing);
  fs::copy_file(kGoodLog, dir / "the log.json", fs::copy_options::overwrite_existing);
  const Outcome r = run_echoloc(
      {"relocate", "--map", (dir / "the map.json").string(), "--log", (dir / "the log.json").string(), "--frame", "2"});
  expect_success(r);
  const std::vector<json> objects = json_lines(r.out);
  ASSERT_EQ(objects.size(), 1u) << r;
  expect_result(objects[0], 2, 2);
}

TEST(CliGood, BatchSingleScansToStdout) {
  const Outcome r = run_echoloc(batch_args({"--window", "1", "--out", "-"}));
  expect_success(r);
  const std::vector<json> objects = json_lines(r.out);
  ASSERT_EQ(objects.size(), 3u) << r;  // one line per frame
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    expect_result(objects[static_cast<std::size_t>(k)], k, k);
  }
}

TEST(CliGood, BatchWindowAndStrideToFile) {
  const fs::path out = scratch() / "batch out.jsonl";
  const Outcome r = run_echoloc(batch_args({"--window", "2", "--stride", "1", "--out", out.string()}));
  expect_success(r);
  EXPECT_EQ(r.out, "") << r;
  const std::vector<json> objects = json_lines(read_file(out));
  ASSERT_EQ(objects.size(), 2u);
  expect_result(objects[0], 0, 1);
  expect_result(objects[1], 1, 2);
}

// Segment ends W-1, W-1+S, ...: a stride beyond the log gives the first segment only (and must
// not overflow into negative frame indices).
TEST(CliGood, BatchStrideBeyondTheLogGivesTheFirstSegmentOnly) {
  const Outcome r = run_echoloc(batch_args({"--window", "2", "--stride", std::to_string(INT_MAX)}));
  expect_success(r);
  const std::vector<json> objects = json_lines(r.out);
  ASSERT_EQ(objects.size(), 1u) << r;
  expect_result(objects[0], 0, 1);
}

// Runs align of `global` against `local` and returns its result object.
json align_result(const std::string& global, const std::string& local) {
  const Outcome r = run_echoloc({"align", "--map", global, "--local", local});
  expect_success(r);
  const std::vector<json> objects = json_lines(r.out);
  EXPECT_EQ(objects.size(), 1u) << r;
  if (objects.size() != 1) return json::object();
  const json& j = objects[0];
  EXPECT_TRUE(j.contains("solutions") && j["solutions"].is_array()) << j;
  EXPECT_TRUE(j.contains("elapsed_ms") && j["elapsed_ms"].is_number()) << j;
  return j;
}

double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

void expect_best_pose(const json& result, double x, double y, double theta) {
  ASSERT_TRUE(result.contains("solutions") && result["solutions"].is_array()) << result;
  ASSERT_FALSE(result["solutions"].empty()) << result;
  const json& best = result["solutions"][0];
  EXPECT_NEAR(best["x"].get<double>(), x, 1e-3) << best;
  EXPECT_NEAR(best["y"].get<double>(), y, 1e-3) << best;
  EXPECT_NEAR(angle_diff(best["theta"].get<double>(), theta), 0.0, 1e-3) << best;
}

TEST(CliGood, AlignGoodMapWithItself) {
  const json result = align_result(kGoodMap, kGoodMap);
  ASSERT_FALSE(result.empty());
  const std::size_t features = json::parse(read_file(kGoodMap))["features"].size();
  if (result["solutions"].empty()) GTEST_SKIP() << "good-map too small for alignment; see AlignRoomWithItself";
  expect_best_pose(result, 0.0, 0.0, 0.0);
  EXPECT_EQ(result["solutions"][0]["matches"].get<std::size_t>(), features) << result;
}

// A 6 x 4 m room: 4 walls, 4 corners and 2 cylinders placed off-centre (no symmetry), as seen
// from a frame whose origin lies at `origin` = (x, y, theta) in the room's frame.
std::string room_map(double ox, double oy, double ot) {
  const double c = std::cos(ot), s = std::sin(ot);
  auto local = [&](double px, double py) {  // origin^-1 * p
    const double dx = px - ox, dy = py - oy;
    return json::array({c * dx + s * dy, -s * dx + c * dy});
  };
  json features = json::array();
  const double corners[4][2] = {{0, 0}, {6, 0}, {6, 4}, {0, 4}};
  for (int i = 0; i < 4; ++i) {
    const auto& a = corners[i];
    const auto& b = corners[(i + 1) % 4];
    features.push_back({{"type", "plane"}, {"a", local(a[0], a[1])}, {"b", local(b[0], b[1])}});
  }
  for (const auto& p : corners) features.push_back({{"type", "corner"}, {"p", local(p[0], p[1])}});
  features.push_back({{"type", "cylinder"}, {"c", local(1.5, 1.0)}, {"r", 0.2}});
  features.push_back({{"type", "cylinder"}, {"c", local(4.2, 2.9)}, {"r", 0.3}});
  return json{{"format", "echoloc-map/1"}, {"name", "6x4 room"}, {"features", features}}.dump(2);
}

TEST(CliGood, AlignRoomWithItself) {
  const fs::path room = scratch() / "room 6x4.json";
  write_file(room, room_map(0.0, 0.0, 0.0));
  const json result = align_result(room.string(), room.string());
  expect_best_pose(result, 0.0, 0.0, 0.0);
  if (!result["solutions"].empty()) {
    EXPECT_EQ(result["solutions"][0]["matches"].get<int>(), 10) << result;
  }
}

// Each solution is the pose of N's origin in M's frame.
TEST(CliGood, AlignRoomWithMovedCopy) {
  const fs::path room = scratch() / "room.json";
  const fs::path moved = scratch() / "room moved.json";
  write_file(room, room_map(0.0, 0.0, 0.0));
  write_file(moved, room_map(2.0, 1.5, 0.4));
  expect_best_pose(align_result(room.string(), moved.string()), 2.0, 1.5, 0.4);
}

TEST(CliGood, MapDeriveWritesReadableMap) {
  const fs::path out = scratch() / "derived map.json";
  const Outcome r = run_echoloc({"map", "derive", "--map", kGoodMap, "--out", out.string()});
  expect_success(r);
  EXPECT_EQ(r.out, "") << r;
  const json j = json::parse(read_file(out), nullptr, false);
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j.value("format", ""), "echoloc-map/1");
  ASSERT_TRUE(j.contains("features") && j["features"].is_array());
  EXPECT_FALSE(j["features"].empty());
  // And the derived map is valid input again.
  const Outcome again = run_echoloc({"relocate", "--map", out.string(), "--log", kGoodLog, "--frame", "0"});
  expect_success(again);
}

}  // namespace
