// The echoloc-sensor/1 file (data/sensor_file.h): round trip, the good fixture, and every bad
// fixture of tests/data/bad/sensor-*.json rejected as its README row says.
#include "data/sensor_file.h"

#include <gtest/gtest.h>

#include "geometry/errors.h"
#include "support/bad_inputs.h"

namespace echoloc {
namespace {

constexpr double kDeg = SensorModel::kDeg;

TEST(SensorFile, RoundTripsAModel) {
  SensorModel m;
  m.response(TargetType::Plane) = {24.5 * kDeg, 0.91};
  m.response(TargetType::Edge) = {12.0 * kDeg, 0.4};
  m.sigma0 = 0.013;
  m.sigma_per_metre = 0.02;
  m.outlier_rate = 0.17;
  SensorFileInfo info;
  info.returns = {120, -1, 33, 0};
  info.source = "drive.json";
  SensorFileInfo back;
  const SensorModel r = parse_sensor_model(to_json(m, info), "mem", &back);
  for (int t = 0; t < 4; ++t) {
    EXPECT_NEAR(r.types[t].cone, m.types[t].cone, 1e-12);
    EXPECT_EQ(r.types[t].detection, m.types[t].detection);
  }
  EXPECT_EQ(r.sigma0, m.sigma0);
  EXPECT_EQ(r.sigma_per_metre, m.sigma_per_metre);
  EXPECT_EQ(r.outlier_rate, m.outlier_rate);
  EXPECT_EQ(back.returns, info.returns);
  EXPECT_EQ(back.source, info.source);
}

TEST(SensorFile, TheGoodFixtureIsTheDefaultModel) {
  const SensorModel m = read_sensor_model(std::string(ECHOLOC_SOURCE_DIR) + "/tests/data/good-sensor.json");
  const SensorModel d = SensorModel::polaroid();
  for (int t = 0; t < 4; ++t) {
    EXPECT_NEAR(m.types[t].cone, d.types[t].cone, 1e-12);
    EXPECT_EQ(m.types[t].detection, d.types[t].detection);
  }
  EXPECT_EQ(m.sigma0, d.sigma0);
  EXPECT_EQ(m.sigma_per_metre, d.sigma_per_metre);
}

TEST(SensorFile, RejectsEveryBadFixtureAsDocumented) {
  const std::vector<testing::BadInput> rows = testing::bad_inputs("sensor-");
  EXPECT_GE(rows.size(), 5u);
  for (const testing::BadInput& f : rows) {
    SCOPED_TRACE(f.file);
    const std::string path = testing::kBadInputs + "/" + f.file;
    testing::expect_message(testing::input_error([&] { read_sensor_model(path); }), path, f.where, f.problem);
  }
  testing::expect_table_covers_every_file("sensor-");
}

TEST(SensorModel, SingleConeIsTheThesissBetaForEveryType) {
  const SensorModel m = SensorModel::single(50 * kDeg);
  EXPECT_TRUE(m.single_cone());
  EXPECT_EQ(m.widest_cone(), 50 * kDeg);
  EXPECT_FALSE(SensorModel::polaroid().single_cone());
  EXPECT_EQ(SensorModel::polaroid().widest_point_cone(), 40 * kDeg);
  EXPECT_NEAR(SensorModel::polaroid().sigma(3.0), 0.04, 1e-12);
  SensorModel bad;
  bad.response(TargetType::Corner).cone = -0.1;
  EXPECT_THROW(bad.validate(), ConfigError);
}

}  // namespace
}  // namespace echoloc
