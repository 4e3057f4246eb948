// Local maps fused from several vantage points (local_mapping/local_map.h): each fusion case
// from exact geometry, outliers left unexplained, and a simulated corridor drive.
#include "local_mapping/local_map.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "data/observations.h"
#include "data/rings.h"
#include "data/simulator.h"
#include "data/trajectory.h"
#include "geometry/distances.h"
#include "geometry/errors.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Observation obs(Eigen::Vector2d s, double axis, double range, int frame) {
  Observation o;
  o.sensor = {s.x(), s.y(), axis};
  o.range = range;
  o.frame = frame;
  return o;
}

int count(const LocalMap& m, TargetType type) {
  int n = 0;
  for (const LocalFeature& f : m.features) n += f.target.type == type;
  return n;
}

TEST(LocalMap, ReturnsOfSensorsDrivingAlongAWallFuseIntoOnePlane) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Observation> o;
  for (int k = 0; k < 20; ++k)  // wall y = 1.8, three sensors looking up at 75, 90, 105 deg
    for (int j = -1; j <= 1; ++j) o.push_back(obs({0.15 * k, 0.0}, (90 + 15 * j) * kDeg, 1.8 + noise(rng), k));
  const LocalMap m = build_local_map(o);
  ASSERT_EQ(m.features.size(), 1u);
  const Target& wall = m.features[0].target;
  ASSERT_EQ(wall.type, TargetType::Plane);
  EXPECT_NEAR(wall.a.y(), 1.8, 0.02);
  EXPECT_NEAR(wall.b.y(), 1.8, 0.02);
  EXPECT_GT((wall.b - wall.a).norm(), 2.5);  // the specular points span the drive
  EXPECT_EQ(m.features[0].support.size(), o.size());
  EXPECT_TRUE(m.unexplained.empty());
}

TEST(LocalMap, ReturnsOfACornerApproachedFromSeveralPlacesFuseIntoOnePoint) {
  const Eigen::Vector2d corner(4.0, 1.5);
  std::vector<Observation> o;
  for (int k = 0; k < 15; ++k) {
    const Eigen::Vector2d s(0.15 * k, 0.0);
    const Eigen::Vector2d to = corner - s;
    const double bearing = std::atan2(to.y(), to.x());
    for (int j = -1; j <= 1; ++j) o.push_back(obs(s, bearing + 10 * j * kDeg, to.norm(), k));
  }
  const LocalMap m = build_local_map(o);
  ASSERT_EQ(m.features.size(), 1u);
  EXPECT_EQ(m.features[0].target.type, TargetType::Corner);
  EXPECT_LT((m.features[0].target.a - corner).norm(), 0.02);
  EXPECT_LT(m.features[0].sigma_position, 0.5);
}

TEST(LocalMap, APillarSeenFromAroundFusesIntoACylinder) {
  const Eigen::Vector2d centre(0.0, 0.0);
  std::vector<Observation> o;
  for (int k = 0; k < 16; ++k) {  // a 150 degree arc of views, 2 m from the centre
    const double a = (-75.0 + 10.0 * k) * kDeg;
    const Eigen::Vector2d s = 2.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
    o.push_back(obs(s, a + std::numbers::pi, 2.0 - 0.25, k));
  }
  const LocalMap m = build_local_map(o);
  ASSERT_EQ(m.features.size(), 1u);
  ASSERT_EQ(m.features[0].target.type, TargetType::Cylinder);
  EXPECT_LT(m.features[0].target.a.norm(), 0.03);
  EXPECT_NEAR(m.features[0].target.radius, 0.25, 0.03);
}

TEST(LocalMap, ReturnsThatFitNoTargetAreLeftUnexplained) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> range(0.5, 6.0);
  std::vector<Observation> o;
  for (int k = 0; k < 20; ++k)
    for (int j = -1; j <= 1; ++j) o.push_back(obs({0.15 * k, 0.0}, (90 + 15 * j) * kDeg, 1.8, k));
  const std::size_t wall = o.size();
  for (int k = 0; k < 12; ++k) o.push_back(obs({0.15 * k, 0.0}, -90 * kDeg, range(rng), k));  // multipath, people
  const LocalMap m = build_local_map(o);
  EXPECT_EQ(count(m, TargetType::Plane), 1);
  EXPECT_GE(m.unexplained.size(), 10u);
  for (int k : m.unexplained) EXPECT_GE(std::size_t(k), wall);
}

// The fraction of a local map's features lying on the map's features at the true pose.
double on_map_fraction(const LocalMap& m, const FeatureMap& map, const Pose2& at) {
  int on_map = 0;
  for (const LocalFeature& f : m.features) {
    const Eigen::Vector2d a = at.transform(f.target.a);
    const Eigen::Vector2d b = at.transform(f.target.type == TargetType::Plane ? f.target.b : f.target.a);
    double nearest = 1e9;
    for (const Feature& g : map.features) {
      const Target& t = g.target;
      const Eigen::Vector2d tb = t.type == TargetType::Plane ? t.b : t.a;
      nearest = std::min(nearest,
                         std::max(point_segment_distance(a, t.a, tb), point_segment_distance(b, t.a, tb)) - t.radius);
    }
    on_map += nearest < 0.15;
  }
  return m.features.empty() ? 0.0 : double(on_map) / double(m.features.size());
}

TEST(LocalMap, SimulatedCorridorDrivesGiveFeaturesOnTheMapsWalls) {
  const testing::TestScene corridor = testing::corridor(20.0, 11);
  const Scene scene = make_scene(corridor.map);
  const std::vector<Eigen::Vector2d> path{{1.0, 1.1}, {8.0, 1.1}};
  const Trajectory truth = drive_path(path);
  // Ideal sonar: nearly every fused feature is a real one (measured 16 of 19; the rest are
  // collinear wall pieces joined across a recess by echoes off its edges, which this strict
  // check counts as off the map). Realistic sonar (multipath mirror images are consistent
  // across views, crosstalk, misses): most are; alignment tolerates the rest.
  for (const auto& [model, floor] :
       {std::pair{SimulatorConfig::ideal(), 0.8}, std::pair{SimulatorConfig::realistic(), 0.5}}) {
    std::mt19937_64 rng(4);
    const SonarLog log = simulate_trajectory(scene, ring_by_name("b21"), truth, model, OdometryConfig{}, rng);
    const int last = int(log.frames.size()) - 1;
    const LocalMap m = build_local_map(observations(log, 0, last));
    ASSERT_GE(m.features.size(), 6u);
    EXPECT_GE(count(m, TargetType::Plane), 2);
    const double fraction = on_map_fraction(m, corridor.map, *log.frames[last].truth);
    EXPECT_GE(fraction, floor) << m.features.size() << " features";
    RecordProperty(floor > 0.7 ? "ideal_on_map" : "realistic_on_map", std::to_string(fraction));
  }
}

TEST(LocalMap, InvalidConfigsThrowConfigError) {
  LocalMapConfig c;
  c.min_support = 2;
  EXPECT_THROW(build_local_map({}, c), ConfigError);
  c = {};
  c.range_tolerance = std::nan("");
  EXPECT_THROW(build_local_map({}, c), ConfigError);
  EXPECT_TRUE(build_local_map({}).features.empty());
}

}  // namespace
}  // namespace echoloc
