// `echoloc batch` and `evaluate` as an Open MPI job (cli/distribute.h, docs/mpi.md): 1, 2 and 4
// ranks (oversubscribed on this machine, loopback only) write what one process writes, every
// shipped drive in one manifest; a rank that fails fails the job with its message and leaves no
// file. Skipped when the build has no MPI or mpirun is not there.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/masked.h"
#include "support/subprocess.h"

namespace {

namespace fs = std::filesystem;
using echoloc::testing::ProcessOutcome;
using echoloc::testing::run_process;

const std::string kBinary = ECHOLOC_BINARY;
const std::string kMpiexec = ECHOLOC_MPIEXEC;
const std::string kRoot = ECHOLOC_SOURCE_DIR;
constexpr auto kTimeout = std::chrono::seconds(120);

// Every shipped drive, 10-frame windows, strides that keep the whole manifest near a second of
// CPU (and off the few segments of the corridor and the lobby that take seconds).
const std::vector<std::pair<std::string, int>> kDrives = {
    {"box", 8}, {"building1", 30}, {"building5", 30}, {"infinite_corridor", 110}, {"lobby7", 45}, {"museum", 12}};

class Mpi : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kMpiexec.empty()) GTEST_SKIP() << "built without MPI (CMake found none, or ECHOLOC_WITH_MPI=OFF)";
    if (::access(kMpiexec.c_str(), X_OK) != 0) GTEST_SKIP() << kMpiexec << " is not there (openmpi-bin)";
    // CI runs as root; Open MPI refuses that without both variables.
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    ::setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
    std::string pattern = (fs::temp_directory_path() / "echoloc-mpi-test-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  ProcessOutcome mpirun(int ranks, const std::vector<std::string>& args) const {
    std::vector<std::string> all = {"--oversubscribe",     "--mca", "btl", "self,vader", "-n",
                                    std::to_string(ranks), kBinary};
    all.insert(all.end(), args.begin(), args.end());
    return run_process(kMpiexec, all, kTimeout);
  }
  static ProcessOutcome alone(const std::vector<std::string>& args) { return run_process(kBinary, args, kTimeout); }

  std::string manifest() const {
    nlohmann::json jobs = nlohmann::json::array();
    for (const auto& [env, stride] : kDrives)
      jobs.push_back({{"name", env},
                      {"map", kRoot + "/maps/environments/" + env + ".json"},
                      {"log", kRoot + "/data/datasets/" + env + "-drive.json"},
                      {"window", 10},
                      {"stride", stride}});
    const std::string path = dir_ + "/all-drives.json";
    std::ofstream(path) << nlohmann::json{{"format", "echoloc-manifest/1"}, {"jobs", jobs}}.dump(1);
    return path;
  }

  std::string dir_;
};

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The file with its wall-clock times masked: the one field that differs run to run.
std::string masked(const std::string& path) { return echoloc::testing::without_elapsed(read(path)); }

// An evaluation's JSON without its timing fields (per segment and summarized).
nlohmann::json untimed(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  for (const char* k : {"median_ms", "p95_ms", "median_cpu_ms", "total_cpu_ms", "index_build_ms"}) j.erase(k);
  for (auto& s : j["per_segment"]) s.erase("elapsed_ms"), s.erase("cpu_ms");
  return j;
}

TEST_F(Mpi, ManifestOfEveryDriveIsTheSingleProcessFileFor1To4Ranks) {
  const std::string m = manifest();
  const ProcessOutcome one = alone({"batch", "--manifest", m, "--out", dir_ + "/alone", "--threads", "1", "--quiet"});
  ASSERT_TRUE(one.exited && one.code == 0) << one;
  for (int ranks : {1, 2, 4}) {
    const std::string out = dir_ + "/ranks" + std::to_string(ranks);
    const ProcessOutcome r = mpirun(ranks, {"batch", "--manifest", m, "--out", out, "--threads", "1", "--quiet"});
    ASSERT_TRUE(r.exited && r.code == 0) << r;
    EXPECT_EQ(r.out, "") << r;
    for (const auto& [env, stride] : kDrives) {
      const std::string a = dir_ + "/alone/" + env + ".jsonl", b = out + "/" + env + ".jsonl";
      ASSERT_TRUE(fs::exists(b)) << b;
      EXPECT_EQ(masked(a), masked(b)) << env << " with " << ranks << " ranks";
    }
    EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}), long(kDrives.size()))
        << "no temporary file is left";
  }
}

TEST_F(Mpi, BatchToStdoutAndEvaluateMatchOneProcess) {
  const std::vector<std::string> drive = {"--map",     kRoot + "/maps/environments/building1.json",
                                          "--log",     kRoot + "/data/datasets/building1-drive.json",
                                          "--window",  "10",
                                          "--stride",  "25",
                                          "--threads", "1"};
  auto with = [&](std::vector<std::string> head) {
    head.insert(head.end(), drive.begin(), drive.end());
    return head;
  };
  const ProcessOutcome one = alone(with({"batch"}));
  const ProcessOutcome two = mpirun(2, with({"batch"}));
  ASSERT_TRUE(one.exited && one.code == 0 && two.exited && two.code == 0) << one << two;
  EXPECT_EQ(echoloc::testing::without_elapsed(one.out), echoloc::testing::without_elapsed(two.out));
  const ProcessOutcome e1 = alone(with({"evaluate", "--json"}));
  const ProcessOutcome e2 = mpirun(2, with({"evaluate", "--json"}));
  ASSERT_TRUE(e1.exited && e1.code == 0 && e2.exited && e2.code == 0) << e1 << e2;
  EXPECT_EQ(untimed(e1.out), untimed(e2.out));
}

TEST_F(Mpi, AFailingSegmentFailsTheJobWithItsMessageAndWritesNothing) {
  // The truth of one segment's last frame removed: evaluate fails there, on whichever rank.
  nlohmann::json log = nlohmann::json::parse(read(kRoot + "/data/datasets/building1-drive.json"));
  log["frames"][59].erase("truth");
  const std::string bad = dir_ + "/no-truth.json";
  std::ofstream(bad) << log.dump();
  const std::string map = kRoot + "/maps/environments/building1.json";
  const ProcessOutcome r = mpirun(3, {"evaluate", "--map", map, "--log", bad, "--window", "10", "--stride", "25",
                                      "--threads", "1", "--html", dir_ + "/report.html"});
  ASSERT_TRUE(r.exited) << r;
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("echoloc: " + bad + ": frame 59 has no truth to evaluate against\n"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(dir_ + "/report.html"));
  // batch on a log that one rank cannot read (an MPMD job: rank 1 is given another path).
  const std::vector<std::string> rest = {"--window", "10", "--stride", "25", "--out", dir_ + "/b.jsonl"};
  std::vector<std::string> args = {
      "--oversubscribe", "--mca", "btl",   "self,vader", "-n",    "1",
      kBinary,           "batch", "--map", map,          "--log", kRoot + "/data/datasets/building1-drive.json"};
  args.insert(args.end(), rest.begin(), rest.end());
  for (const std::string& a : {std::string(":"), std::string("-n"), std::string("1"), kBinary, std::string("batch"),
                               std::string("--map"), map, std::string("--log"), dir_ + "/missing.json"})
    args.push_back(a);
  args.insert(args.end(), rest.begin(), rest.end());
  const ProcessOutcome m = run_process(kMpiexec, args, kTimeout);
  ASSERT_TRUE(m.exited) << m;
  EXPECT_EQ(m.code, 1) << m;
  EXPECT_NE(m.err.find("echoloc: rank 1: " + dir_ + "/missing.json: cannot open"), std::string::npos) << m;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1) << "only the input";
}

}  // namespace
