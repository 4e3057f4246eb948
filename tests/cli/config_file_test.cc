// The tuning file end to end (cli/config_file.h, docs/config.md): `echoloc config --defaults`
// is a file every tuning command accepts and that changes nothing; a file's values apply, the
// command line's win over them; --help prints defaults as a person writes them. The malformed
// files are in tests/data/bad/ (config-*.json, run by cli_test.cc).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/scratch.h"
#include "support/subprocess.h"

namespace echoloc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::expect_failure;
using testing::ProcessOutcome;

const std::string kSource = ECHOLOC_SOURCE_DIR;
const std::string kGoodMap = kSource + "/tests/data/good-map.json";
const std::string kGoodLog = kSource + "/tests/data/good-log.json";
const std::string kDrive = kSource + "/data/datasets/building1-drive.json";
const std::string kMuseum = kSource + "/maps/environments/museum.json";
const std::string kMuseumDrive = kSource + "/data/datasets/museum-drive.json";

fs::path scratch(const std::string& name) { return testing::scratch_dir("config test") / name; }

ProcessOutcome run(const std::vector<std::string>& args) {
  return testing::run_process(ECHOLOC_BINARY, args, std::chrono::seconds(60));
}

void expect_success(const ProcessOutcome& r) {
  ASSERT_TRUE(r.exited) << r;
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.err, "") << r;
}

std::string write(const std::string& name, const json& j) {
  const fs::path path = scratch(name);
  std::ofstream(path) << j.dump(2);
  return path.string();
}

json config(const json& sections) {
  json j = sections;
  j["format"] = "echoloc-config/1";
  return j;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The solutions of a relocate result line, without its timing.
json solutions(const ProcessOutcome& r) { return json::parse(r.out).at("solutions"); }

TEST(ConfigCli, DefaultsAreAFileEveryTuningCommandAcceptsAndThatChangesNothing) {
  const ProcessOutcome d = run({"config", "--defaults"});
  expect_success(d);
  const json defaults = json::parse(d.out);
  EXPECT_EQ(defaults.at("format"), "echoloc-config/1");
  for (const char* section : {"relocation", "mcl", "local-map"}) {
    ASSERT_TRUE(defaults.contains(section)) << d;
    EXPECT_GT(defaults[section].size(), 5u) << section;
  }
  EXPECT_EQ(defaults["relocation"]["beta-deg"], 50.0);
  EXPECT_TRUE(defaults["relocation"]["max-range"].is_null());  // the log's, so no fixed default
  const std::string file = write("defaults.json", defaults);

  const std::vector<std::string> relocate{"relocate", "--map", kGoodMap, "--log", kGoodLog, "--frames", "0:2"};
  std::vector<std::string> with = relocate;
  with.insert(with.end(), {"--config", file});
  const ProcessOutcome plain = run(relocate), configured = run(with);
  expect_success(plain);
  expect_success(configured);
  EXPECT_EQ(solutions(plain), solutions(configured));

  const std::string a = scratch("plain map.json").string(), b = scratch("configured map.json").string();
  expect_success(run({"local-map", "--log", kDrive, "--frames", "0:39", "--out", a}));
  expect_success(run({"local-map", "--log", kDrive, "--frames", "0:39", "--out", b, "--config", file}));
  EXPECT_EQ(slurp(a), slurp(b));

  expect_success(run({"batch", "--map", kGoodMap, "--log", kGoodLog, "--config", file}));
  expect_success(run({"evaluate", "--map", kMuseum, "--log", kMuseumDrive, "--stride", "60", "--method", "both",
                      "--json", "--config", file}));
  expect_success(run({"render", "--map", kGoodMap, "--log", kGoodLog, "--frame", "0", "--out",
                      scratch("picture.svg").string(), "--config", file}));
}

TEST(ConfigCli, TheFileSetsOptionsAndTheCommandLineWins) {
  const std::string strict = write("strict.json", config({{"local-map", {{"min-support", 1000}}}}));
  const std::vector<std::string> fuse{
      "local-map", "--log", kDrive, "--frames", "0:39", "--out", scratch("fused.json").string(), "--config", strict};
  expect_failure(run(fuse), 1, "no feature");  // no feature has 1000 returns
  std::vector<std::string> overridden = fuse;
  overridden.insert(overridden.end(), {"--min-support", "4"});
  expect_success(run(overridden));

  const std::string one = write("one.json", config({{"relocation", {{"max-solutions", 1}, {"max-range", nullptr}}}}));
  const ProcessOutcome r = run({"relocate", "--map", kGoodMap, "--log", kGoodLog, "--frames", "0:2", "--config", one});
  expect_success(r);
  EXPECT_LE(solutions(r).size(), 1u) << r;
  // The mcl section reaches evaluate's filter; relocate, which has none, checks and ignores it.
  const std::string few = write("few particles.json", config({{"mcl", {{"particles", 150}}}}));
  const ProcessOutcome e = run({"evaluate", "--map", kMuseum, "--log", kMuseumDrive, "--stride", "60", "--method",
                                "mcl", "--json", "--config", few});
  expect_success(e);
  EXPECT_EQ(json::parse(e.out).at("particles"), 150) << e;
  expect_success(run({"relocate", "--map", kGoodMap, "--log", kGoodLog, "--frame", "0", "--config", few}));
}

TEST(ConfigCli, AMissingFileIsAnInputErrorAndConfigNeedsDefaults) {
  const std::string nowhere = scratch("nowhere.json").string();
  expect_failure(run({"relocate", "--map", kGoodMap, "--log", kGoodLog, "--frame", "0", "--config", nowhere}), 1,
                 nowhere);
  expect_failure(run({"config"}), 2, "--defaults");
}

TEST(CliHelp, EveryTuningCommandTakesAConfigAndPrintsDefaultsAsWritten) {
  const std::regex long_fraction("[0-9]\\.[0-9]{9,}");
  for (const char* command : {"relocate", "batch", "evaluate", "render", "local-map"}) {
    const ProcessOutcome r = run({command, "--help"});
    expect_success(r);
    EXPECT_NE(r.out.find("--config F"), std::string::npos) << r;
    EXPECT_FALSE(std::regex_search(r.out, long_fraction)) << r;
  }
  for (const char* command : {"simulate", "import", "align"}) {
    const ProcessOutcome r = run({command, "--help"});
    EXPECT_FALSE(std::regex_search(r.out, long_fraction)) << r;
  }
  const ProcessOutcome r = run({"local-map", "--help"});
  EXPECT_NE(r.out.find("(=0.02)"), std::string::npos) << r;  // drift-per-metre
}

TEST(CliNames, RenamedOptionsKeepTheirOldSpelling) {
  // --sigma became --range-sigma (one name per concept, docs/config.md); both give one log.
  const std::string a = scratch("old name.json").string(), b = scratch("new name.json").string();
  const std::vector<std::string> sim{"simulate", "--map", kGoodMap, "--random", "3", "--seed", "5"};
  std::vector<std::string> old_name = sim, new_name = sim;
  old_name.insert(old_name.end(), {"--sigma", "0.05", "--out", a});
  new_name.insert(new_name.end(), {"--range-sigma=0.05", "--out", b});
  expect_success(run(old_name));
  expect_success(run(new_name));
  EXPECT_EQ(slurp(a), slurp(b));
  const ProcessOutcome help = run({"simulate", "--help"});
  EXPECT_NE(help.out.find("--range-sigma"), std::string::npos) << help;
}

}  // namespace
}  // namespace echoloc
