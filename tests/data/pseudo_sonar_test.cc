// The pseudo-sonar (data/pseudo_sonar.h): sonar returns derived from laser scans. Known walls,
// corners, free ends and pillars at known poses give the ranges the specular model says;
// grazing incidence and out-of-cone targets give nothing; only sensors inside the laser's view
// are kept; logs carry truth and odometry.
#include "data/pseudo_sonar.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "data/laser_points.h"
#include "data/rings.h"
#include "geometry/errors.h"
#include "support/laser.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
constexpr double kDeg = std::numbers::pi / 180.0;

PseudoSonarConfig noise_free() {
  PseudoSonarConfig c;
  c.range_sigma = c.range_sigma_per_metre = 0.0;
  return c;
}

// The echo of one sensor (robot-frame pose) with the robot at the origin facing +x.
PseudoEcho echo(const std::vector<Target>& world, const Pose2& sensor, const PseudoSonarConfig& c = noise_free()) {
  const LaserScan scan = testing::laser_scan(world, Pose2{});
  std::mt19937_64 rng(1);
  const std::vector<Pose2> sensors{sensor};
  return pseudo_echoes(laser_points(scan, Pose2{}, 0.0, c.laser_max_range), sensors, c, rng)[0];
}

Pose2 on_ring(double bearing_deg, double radius = 0.26) {
  const double a = bearing_deg * kDeg;
  return {radius * std::cos(a), radius * std::sin(a), a};
}

TEST(PseudoSonar, AWallAheadEchoesAlongItsPerpendicular) {
  const std::vector<Target> wall{Target::plane(V(2, -5), V(2, 5))};
  const PseudoEcho e = echo(wall, on_ring(0));
  EXPECT_EQ(e.kind, PseudoEchoKind::Plane);
  ASSERT_TRUE(e.range);
  EXPECT_NEAR(*e.range, 2.0 - 0.26, 1e-6);
  EXPECT_NEAR(e.point.x(), 2.0, 1e-6);
  EXPECT_NEAR(e.point.y(), 0.0, 1e-6);
  // 10 degrees off the perpendicular: still inside the 30-degree cone; the range is still the
  // perpendicular distance, not the distance along the axis.
  const Pose2 s10 = on_ring(10);
  const PseudoEcho e10 = echo(wall, s10);
  EXPECT_EQ(e10.kind, PseudoEchoKind::Plane);
  EXPECT_NEAR(*e10.range, 2.0 - s10.x, 1e-6);
}

TEST(PseudoSonar, AWallBeyondHalfTheConeIsSilent) {
  const std::vector<Target> wall{Target::plane(V(2, -5), V(2, 5))};
  const PseudoEcho e = echo(wall, on_ring(20));  // the perpendicular is 20 degrees off the axis
  EXPECT_EQ(e.kind, PseudoEchoKind::None);
  EXPECT_FALSE(e.range);
}

TEST(PseudoSonar, GrazingIncidenceGivesNoEcho) {
  // Driving along a corridor wall 1.5 m to the left: the 60-degree sonar meets it obliquely
  // and hears nothing; an 80-degree one hears its perpendicular.
  const std::vector<Target> wall{Target::plane(V(-5, 1.5), V(20, 1.5))};
  EXPECT_EQ(echo(wall, on_ring(60)).kind, PseudoEchoKind::None);
  const Pose2 s80 = on_ring(80);
  const PseudoEcho e = echo(wall, s80);
  EXPECT_EQ(e.kind, PseudoEchoKind::Plane);
  EXPECT_NEAR(*e.range, 1.5 - s80.y, 1e-6);
}

TEST(PseudoSonar, ACornerIsHeardWhereItsWallsAreNot) {
  // Walls x = 3 and y = 1 meet at (3, 1). A sonar at the origin aimed at the corner is 18 degrees
  // off the first wall's perpendicular and 72 off the second's: only the corner echoes.
  const std::vector<Target> room{Target::plane(V(3, -5), V(3, 1)), Target::plane(V(3, 1), V(-5, 1))};
  const double at = std::atan2(1.0, 3.0);
  const PseudoEcho e = echo(room, {0, 0, at});
  EXPECT_EQ(e.kind, PseudoEchoKind::Corner);
  EXPECT_NEAR(*e.range, std::sqrt(10.0), 0.02);
  EXPECT_LT((e.point - V(3, 1)).norm(), 0.02);
}

TEST(PseudoSonar, AFreeWallEndIsAWeakEdge) {
  // A wall ends at (2, 1) with nothing behind it: an edge, heard in its narrow cone...
  const std::vector<Target> wall{Target::plane(V(-5, 1), V(2, 1))};
  const PseudoEcho e = echo(wall, {0, 0, std::atan2(1.0, 2.0)});
  EXPECT_EQ(e.kind, PseudoEchoKind::Edge);
  EXPECT_NEAR(*e.range, std::sqrt(5.0), 0.04);
  EXPECT_EQ(echo(wall, {0, 0, std::atan2(1.0, 2.0) + 10 * kDeg}).kind, PseudoEchoKind::None);  // beyond 7.5 deg
  // ... and only up to edge_max_range (5 m).
  const std::vector<Target> far{Target::plane(V(-5, 3), V(5.5, 3))};
  EXPECT_EQ(echo(far, {0, 0, std::atan2(3.0, 5.5)}).kind, PseudoEchoKind::None);
}

TEST(PseudoSonar, APersonEchoesFromTheNearestPointOfTheBody) {
  const std::vector<Target> person{Target::cylinder(V(2, 0.3), 0.2)};
  const PseudoEcho e = echo(person, {0, 0, 0});
  EXPECT_EQ(e.kind, PseudoEchoKind::Cylinder);
  EXPECT_NEAR(*e.range, V(2, 0.3).norm() - 0.2, 0.02);
}

TEST(PseudoSonar, TheNearestEchoWins) {
  // A pillar in front of a wall: the pillar's surface comes first.
  const std::vector<Target> world{Target::plane(V(4, -5), V(4, 5)), Target::cylinder(V(2, 0), 0.2)};
  const PseudoEcho e = echo(world, {0, 0, 0});
  EXPECT_EQ(e.kind, PseudoEchoKind::Cylinder);
  EXPECT_NEAR(*e.range, 1.8, 0.02);
}

TEST(PseudoSonar, RangeNoiseGrowsWithRangeAndIsClamped) {
  const std::vector<Target> wall{Target::plane(V(8, -5), V(8, 5))};
  PseudoSonarConfig c;  // 1 % of range
  double sum = 0, sum2 = 0;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    const LaserScan scan = testing::laser_scan(wall, Pose2{});
    std::mt19937_64 rng(100 + k);
    const std::vector<Pose2> sensors{{0, 0, 0}};
    const double r = *pseudo_echoes(laser_points(scan, Pose2{}, 0.0, 50.0), sensors, c, rng)[0].range;
    sum += r - 8.0;
    sum2 += (r - 8.0) * (r - 8.0);
  }
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.08, 0.015);
  c.max_range = 5.0;  // the wall is now out of range
  EXPECT_EQ(echo(wall, {0, 0, 0}, c).kind, PseudoEchoKind::None);
}

TEST(PseudoSonar, KeepsOnlySensorsWhoseConeTheLaserSees) {
  const PseudoSonarConfig c;  // view_beta 30 degrees
  auto bearings = [&](double from, double to) {
    std::vector<int> out;
    for (int i : sensors_in_view(ring_b21(), from, to, c)) out.push_back(int(std::lround(ring_b21()[i].theta / kDeg)));
    return out;
  };
  EXPECT_EQ(bearings(-90 * kDeg, 90 * kDeg), (std::vector<int>{0, 15, 30, 45, 60, 75, -75, -60, -45, -30, -15}));
  EXPECT_EQ(bearings(-90 * kDeg, 89 * kDeg), (std::vector<int>{0, 15, 30, 45, 60, -75, -60, -45, -30, -15}));
}

CarmenLog drive() {  // five scans along a corridor
  const std::vector<Target> corridor{Target::plane(V(-5, 1.2), V(30, 1.2)), Target::plane(V(-5, -1.2), V(30, -1.2)),
                                     Target::plane(V(12, -1.2), V(12, 1.2))};
  CarmenLog log;
  for (int k = 0; k < 5; ++k) log.scans.push_back(testing::laser_scan(corridor, {1.5 * k, 0.1 * k, 0.02 * k}));
  for (std::size_t k = 0; k < log.scans.size(); ++k) log.scans[k].t = double(k);
  return log;
}

TEST(PseudoSonarLog, FramesCarryTruthAndOdometryFromTheTruth) {
  const CarmenLog carmen = drive();
  const SonarLog log = pseudo_sonar_log(carmen, ring_b21(), PseudoSonarConfig{}, OdometryConfig::perfect(), 7);
  ASSERT_EQ(log.frames.size(), 5u);
  EXPECT_EQ(log.sensors.size(), 11u);  // the test laser sees -90..+90
  EXPECT_EQ(log.min_range, 0.15);
  EXPECT_EQ(log.max_range, 10.0);
  for (std::size_t k = 0; k < 5; ++k) {
    ASSERT_TRUE(log.frames[k].truth);
    EXPECT_EQ(log.frames[k].truth->x, carmen.scans[k].pose.x);
    EXPECT_EQ(log.frames[k].t, double(k));
    EXPECT_EQ(log.frames[k].ranges.size(), log.sensors.size());
    // Perfect odometry: the increments are the truth's.
    const Pose2 d_odom = log.frames[0].odom.inverse().compose(log.frames[k].odom);
    const Pose2 d_true = log.frames[0].truth->inverse().compose(*log.frames[k].truth);
    EXPECT_NEAR(d_odom.x, d_true.x, 1e-9);
    EXPECT_NEAR(d_odom.y, d_true.y, 1e-9);
    EXPECT_NEAR(d_odom.theta, d_true.theta, 1e-9);
  }
  // The end wall ahead: out of range (11.7 m) from the first pose, heard by the forward sonar
  // at its perpendicular distance from the last; the corridor walls run past at grazing angles.
  EXPECT_FALSE(log.frames[0].ranges[0]);
  const Pose2 s = carmen.scans[4].pose.compose(log.sensors[0]);
  ASSERT_TRUE(log.frames[4].ranges[0]);
  EXPECT_NEAR(*log.frames[4].ranges[0], 12.0 - s.x, 0.2);  // 1 % noise
}

TEST(PseudoSonarLog, SelectsScansAndIsReproducible) {
  const CarmenLog carmen = drive();
  const PseudoSonarConfig c;
  const OdometryConfig odo;  // drifting
  EXPECT_EQ(pseudo_sonar_log(carmen, ring_b21(), c, odo, 1, 2).frames.size(), 3u);
  const SonarLog odd = pseudo_sonar_log(carmen, ring_b21(), c, odo, 1, 2, 1);
  ASSERT_EQ(odd.frames.size(), 2u);
  EXPECT_EQ(odd.frames[0].truth->x, carmen.scans[1].pose.x);
  EXPECT_EQ(to_json(pseudo_sonar_log(carmen, ring_b21(), c, odo, 3)),
            to_json(pseudo_sonar_log(carmen, ring_b21(), c, odo, 3)));
  EXPECT_NE(to_json(pseudo_sonar_log(carmen, ring_b21(), c, odo, 3)),
            to_json(pseudo_sonar_log(carmen, ring_b21(), c, odo, 4)));
  PseudoSonarCounts counts;
  const SonarLog log = pseudo_sonar_log(carmen, ring_b21(), c, odo, 3, 1, 0, &counts);
  std::size_t total = 0;
  for (std::size_t n : counts.by_kind) total += n;
  EXPECT_EQ(total, log.frames.size() * log.sensors.size());
  EXPECT_THROW(pseudo_sonar_log(carmen, ring_b21(), c, odo, 3, 1, 9), ConfigError);
}

TEST(PseudoSonarLog, RealSampleGivesAValidLog) {
  const CarmenLog carmen = read_carmen(std::string(ECHOLOC_SOURCE_DIR) + "/tests/data/carmen/csail-sample.log");
  const SonarLog log = pseudo_sonar_log(carmen, ring_b21(), PseudoSonarConfig{}, OdometryConfig{}, 1);
  EXPECT_EQ(log.frames.size(), carmen.scans.size());
  EXPECT_EQ(log.sensors.size(), 11u);  // 361 beams, -90..+90
  int echoes = 0;
  for (const Frame& f : log.frames)
    for (const auto& r : f.ranges) {
      if (!r) continue;
      ++echoes;
      EXPECT_GE(*r, log.min_range);
      EXPECT_LE(*r, log.max_range);
    }
  EXPECT_GT(echoes, int(log.frames.size()));  // more than one echo per frame on average
  EXPECT_NO_THROW(parse_log(to_json(log), "round trip"));
}

TEST(PseudoSonar, RejectsBadConfig) {
  PseudoSonarConfig c;
  c.plane_beta = -1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.max_range = c.min_range;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.range_sigma_per_metre = -0.1;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  const std::vector<Pose2> ring{{0, 0, 0}};
  CarmenLog carmen = drive();
  for (LaserScan& s : carmen.scans) s.start_angle = 1.0, s.angular_resolution = 0.001;  // a 10-degree view, off-axis
  EXPECT_THROW(pseudo_sonar_log(carmen, ring, c, OdometryConfig{}, 1), ConfigError);
}

}  // namespace
}  // namespace echoloc
