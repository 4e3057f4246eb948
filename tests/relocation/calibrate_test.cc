// echoloc calibrate's library half (relocation/calibrate.h): fitted on a log simulated with a
// known sonar, it recovers that sonar's parameters; it refuses logs it cannot fit.
#include "relocation/calibrate.h"

#include <random>

#include <gtest/gtest.h>

#include "data/rings.h"
#include "data/simulator.h"
#include "geometry/errors.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

constexpr double kDeg = SensorModel::kDeg;

// A log of `frames` true poses drawn at random in the gallery (random headings: every offset
// from a target's bearing occurs), each with the simulator's ring scan at that pose.
SonarLog simulated_log(const testing::TestScene& scene, const SimulatorConfig& config, int frames, unsigned seed) {
  std::mt19937_64 rng(seed);
  const Simulator sim(make_scene(scene.map), config);
  SonarLog log;
  log.sensors = ring_b21();
  log.min_range = config.model.min_range;
  log.max_range = config.model.max_range;
  for (int k = 0; k < frames; ++k) {
    Frame f;
    f.t = k;
    const Pose2 truth = testing::random_pose(scene, rng, 0.45);
    f.odom = truth;
    f.truth = truth;
    f.ranges = sim.scan(log.sensors, truth, rng);
    log.frames.push_back(f);
  }
  return log;
}

void expect_within(double fitted, double truth, double share, const char* what) {
  EXPECT_NEAR(fitted, truth, share * truth) << what << ": fitted " << fitted << ", simulated " << truth;
}

// The realistic simulator (per-type cones, edge misses, noise growing with range, multi-bounce
// and crosstalk): each cone and the noise's sigma0 and k within 10 % of the simulator's own.
// Then with cones set apart from the default model, so that the fit cannot simply return its
// prior, and without multi-bounce and crosstalk (an echo that arrives first masks the targets
// behind it, which lowers the detection seen: 0.85 for planes with them): the detection of
// planes and corners within 15 % (it comes out 10-12 % low: a return between a wall and a
// corner at nearly its range can be matched to the other).
TEST(Calibrate, RecoversTheSimulatorsOwnParameters) {
  const testing::TestScene scene = testing::gallery();
  for (const auto& [plane, corner, edge, cylinder] :
       {std::array{30.0, 40.0, 15.0, 30.0}, std::array{24.0, 50.0, 20.0, 36.0}}) {
    const bool effects = plane == 30.0;
    SimulatorConfig sim = SimulatorConfig::realistic();
    if (!effects) sim.multipath.probability = sim.crosstalk.probability = 0.0;
    sim.plane.beta = plane * kDeg;
    sim.corner.beta = corner * kDeg;
    sim.edge.beta = edge * kDeg;
    sim.edge.max_range = 0.0;  // edges heard as far as the rest: detection is one number
    sim.cylinder.beta = cylinder * kDeg;
    sim.range_sigma = 0.02;
    sim.range_sigma_per_metre = 0.015;
    const SensorModel truth = sim.sensor_model();
    const SonarLog log = simulated_log(scene, sim, 700, 11);
    CalibrationConfig c;
    c.min_range = log.min_range;
    c.max_range = log.max_range;
    const Calibration cal = calibrate(make_scene(scene.map), log, c);
    for (TargetType t : {TargetType::Plane, TargetType::Corner, TargetType::Edge, TargetType::Cylinder}) {
      SCOPED_TRACE(to_string(t));
      EXPECT_TRUE(cal.types[static_cast<int>(t)].fitted);
      expect_within(cal.model.cone(t), truth.cone(t), 0.10, "cone");
    }
    for (TargetType t : {TargetType::Plane, TargetType::Corner}) {
      if (effects) continue;
      SCOPED_TRACE(to_string(t));
      expect_within(cal.model.response(t).detection, truth.response(t).detection, 0.15, "detection");
    }
    expect_within(cal.model.sigma0, truth.sigma0, 0.10, "sigma0");
    expect_within(cal.model.sigma_per_metre, truth.sigma_per_metre, 0.10, "sigma per metre");
    EXPECT_GE(cal.model.outlier_rate, 0.0);
    EXPECT_LT(cal.model.outlier_rate, 0.3);
  }
}

TEST(Calibrate, RefusesALogWithoutTruth) {
  const testing::TestScene scene = testing::gallery();
  SonarLog log = simulated_log(scene, SimulatorConfig::realistic(), 5, 3);
  for (Frame& f : log.frames) f.truth.reset();
  try {
    calibrate(make_scene(scene.map), log, CalibrationConfig{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no frame has a true pose"), std::string::npos) << e.what();
  }
}

TEST(Calibrate, RefusesTooFewReturnsOfAType) {
  const testing::TestScene scene = testing::gallery();
  const SonarLog log = simulated_log(scene, SimulatorConfig::realistic(), 20, 4);
  CalibrationConfig c;
  c.min_returns = 200;
  c.fit = {false, false, true, false};  // edges only: a few dozen returns in 20 frames
  try {
    calibrate(make_scene(scene.map), log, c);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("returns of edges at their true poses, too few"), std::string::npos)
        << e.what();
  }
  // Types not asked for keep the prior, and need no returns.
  c.min_returns = 5;
  c.fit = {true, false, false, false};
  const Calibration cal = calibrate(make_scene(scene.map), log, c);
  EXPECT_FALSE(cal.types[static_cast<int>(TargetType::Edge)].fitted);
  EXPECT_EQ(cal.model.cone(TargetType::Edge), SensorModel{}.cone(TargetType::Edge));
}

}  // namespace
}  // namespace echoloc
