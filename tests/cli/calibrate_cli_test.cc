// `echoloc calibrate` end to end: the table and the echoloc-sensor/1 file it writes, which
// `relocate --sensor-model` reads back; a log without truth and too few returns of a type are
// bad input (one line naming the log, exit 1).
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "data/sensor_file.h"
#include "support/scratch.h"
#include "support/subprocess.h"

namespace echoloc {
namespace {

const std::string kRoot = ECHOLOC_SOURCE_DIR;
const std::string kMuseum = kRoot + "/maps/environments/museum.json";
const std::string kDrive = kRoot + "/data/datasets/museum-drive.json";

testing::ProcessOutcome echoloc(const std::vector<std::string>& args) {
  return testing::run_process(ECHOLOC_BINARY, args, std::chrono::seconds(120));
}

TEST(CalibrateCli, WritesAModelThatRelocateReads) {
  const std::string out = testing::scratch_path("museum-sensor.json").string();
  const auto r = echoloc({"calibrate", "--map", kMuseum, "--log", kDrive, "--out", out});
  ASSERT_EQ(r.code, 0) << r;
  for (const char* word : {"plane", "corner", "edge", "cylinder", "cone_deg", "detection", "range noise"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r;
  const SensorModel m = read_sensor_model(out);
  EXPECT_NEAR(m.cone(TargetType::Plane), 30.0 * SensorModel::kDeg, 3.0 * SensorModel::kDeg);
  const auto back = echoloc({"relocate", "--map", kMuseum, "--log", kDrive, "--frame", "40", "--sensor-model", out});
  EXPECT_EQ(back.code, 0) << back;
}

TEST(CalibrateCli, RefusesALogWithoutTruthAndTooFewReturns) {
  const std::string out = testing::scratch_path("never.json").string();
  const std::string log = kRoot + "/tests/data/good-log.json";  // frame 1 has no truth; 3 frames
  const std::string map = kRoot + "/tests/data/good-map.json";
  testing::expect_failure(echoloc({"calibrate", "--map", map, "--log", log, "--frames", "1:1", "--out", out}), 1,
                          "no frame has a true pose");
  testing::expect_failure(echoloc({"calibrate", "--map", map, "--log", log, "--out", out}), 1, "too few");
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace echoloc
