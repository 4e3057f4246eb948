// Monte Carlo localization, the baseline (baselines/mcl/mcl.h): its models (Thrun et al.'s motion
// model, beam model, low-variance sampler, KLD bound), the expected-range table against the
// simulator's first echo, and the filter converging on a simulated drive.
#include "baselines/mcl/mcl.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "data/rings.h"
#include "data/simulator.h"
#include "data/trajectory.h"
#include "geometry/errors.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Moments {
  double mean = 0, var = 0;
};
Moments moments(const std::vector<double>& v) {
  Moments m;
  for (double x : v) m.mean += x;
  m.mean /= v.size();
  for (double x : v) m.var += (x - m.mean) * (x - m.mean);
  m.var /= v.size() - 1;
  return m;
}

TEST(MclMotionModel, IncrementRecomposesTheOdometry) {
  const Pose2 prev{1.0, 2.0, 0.4}, now{1.8, 2.3, 1.1};
  const OdometryIncrement u = odometry_increment(prev, now);
  const MotionNoise none{0, 0, 0, 0};
  std::mt19937_64 rng(1);
  const Pose2 p = sample_motion_model_odometry(prev, u, none, rng);
  EXPECT_NEAR(p.x, now.x, 1e-12);
  EXPECT_NEAR(p.y, now.y, 1e-12);
  EXPECT_NEAR(p.theta, now.theta, 1e-12);
  // Backwards: a negative translation, not a half turn there and back.
  const OdometryIncrement back = odometry_increment({0, 0, 0}, {-0.2, 0.0, 0.0});
  EXPECT_NEAR(back.trans, -0.2, 1e-12);
  EXPECT_NEAR(back.rot1, 0.0, 1e-12);
  EXPECT_NEAR(back.rot2, 0.0, 1e-12);
  // A turn in place has no rot1.
  const OdometryIncrement turn = odometry_increment({3, 3, 0.5}, {3, 3, 0.8});
  EXPECT_EQ(turn.rot1, 0.0);
  EXPECT_NEAR(turn.rot2, 0.3, 1e-12);
}

// Table 5.6: the direction of travel is rot1, the distance trans and the heading change
// rot1 + rot2, each with its own variance; the samples' moments must match.
TEST(MclMotionModel, SampleMomentsMatchTheIncrementAndTheAlphas) {
  const MotionNoise n{0.1, 0.2, 0.05, 0.02};
  const OdometryIncrement u{0.3, 0.5, -0.2};
  const Pose2 start{2.0, -1.0, 0.7};
  std::mt19937_64 rng(7);
  std::vector<double> rot1, trans, dtheta;
  for (int k = 0; k < 40000; ++k) {
    const Pose2 p = sample_motion_model_odometry(start, u, n, rng);
    rot1.push_back(wrap_angle(std::atan2(p.y - start.y, p.x - start.x) - start.theta));
    trans.push_back(std::hypot(p.x - start.x, p.y - start.y));
    dtheta.push_back(wrap_angle(p.theta - start.theta));
  }
  const double var_rot1 = n.rot_rot * 0.09 + n.rot_trans * 0.25, var_rot2 = n.rot_rot * 0.04 + n.rot_trans * 0.25;
  const double var_trans = n.trans_trans * 0.25 + n.trans_rot * (0.09 + 0.04);
  const Moments r1 = moments(rot1), t = moments(trans), th = moments(dtheta);
  EXPECT_NEAR(r1.mean, 0.3, 0.003);
  EXPECT_NEAR(t.mean, 0.5, 0.002);
  EXPECT_NEAR(th.mean, 0.1, 0.004);
  EXPECT_NEAR(r1.var / var_rot1, 1.0, 0.04);
  EXPECT_NEAR(t.var / var_trans, 1.0, 0.04);
  EXPECT_NEAR(th.var / (var_rot1 + var_rot2), 1.0, 0.04);
}

TEST(MclBeamModel, IntegratesToOneAndPeaksAtTheExpectedRange) {
  MclBeamModel m;
  m.min_range = 0.15;
  m.max_range = 10.0;
  for (std::optional<double> expected :
       {std::optional<double>(3.0), std::optional<double>(9.95), std::optional<double>()}) {
    double total = beam_likelihood(std::nullopt, expected, m);
    const int steps = 200000;
    const double dz = (m.max_range - m.min_range) / steps;
    for (int k = 0; k < steps; ++k) total += beam_likelihood(m.min_range + (k + 0.5) * dz, expected, m) * dz;
    EXPECT_NEAR(total, 1.0, 2e-3) << (expected ? *expected : -1.0);
  }
  EXPECT_GT(beam_likelihood(3.0, 3.0, m), beam_likelihood(3.05, 3.0, m));
  EXPECT_GT(beam_likelihood(3.0, 3.0, m), beam_likelihood(2.95, 3.0, m));
  EXPECT_GT(beam_likelihood(3.05, 3.0, m), 10.0 * beam_likelihood(3.5, 3.0, m));
  // No echo is likely where nothing is expected, unlikely in front of a near wall.
  EXPECT_GT(beam_likelihood(std::nullopt, std::nullopt, m), 10.0 * beam_likelihood(std::nullopt, 2.0, m));
  // A range at max_range is no echo.
  EXPECT_EQ(beam_likelihood(10.0, 2.0, m), beam_likelihood(std::nullopt, 2.0, m));
}

TEST(MclResampler, LowVarianceKeepsTheWeightsProportions) {
  const std::vector<double> w{1.0, 0.0, 2.0, 3.0, 4.0};
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<int> count(w.size(), 0);
    for (int i : low_variance_sample(w, 1000, rng)) ++count[i];
    EXPECT_EQ(count[1], 0);
    for (int i : {0, 2, 3, 4}) EXPECT_NEAR(count[i], 100 * w[i], 1.0) << i;
  }
  EXPECT_THROW(low_variance_sample(std::vector<double>{0.0, 0.0}, 3, rng), ConfigError);
}

TEST(MclKld, BoundIsTheChiSquareQuantileOverTwoEpsilon) {
  // chi^2 with 99 degrees of freedom, upper 1 % quantile: 134.642 (Wilson-Hilferty is within 0.1 %).
  EXPECT_NEAR(kld_sample_bound(100, 0.05, 2.326), 134.642 / 0.1, 3.0);
  EXPECT_LT(kld_sample_bound(10, 0.05, 2.326), kld_sample_bound(11, 0.05, 2.326));
  EXPECT_GT(kld_sample_bound(10, 0.02, 2.326), kld_sample_bound(10, 0.05, 2.326));
}

// The table's target at a cell centre and bin-centre heading is the simulator's first echo there.
TEST(MclMap, ExpectedRangeIsTheFirstEchoOfTheSameModel) {
  const testing::TestScene scene = testing::gallery();
  MclMapConfig c;
  c.sensor = SensorModel::single(50 * kDeg);
  c.min_range = 0.15;
  const MclMap table(scene.map, c);
  const SonarModel model{c.sensor.cone(TargetType::Plane), c.min_range, c.max_range};
  const V origin = table.scene().bounds().min();
  std::mt19937_64 rng(5);
  int echoes = 0, silent = 0;
  for (int k = 0; k < 3000; ++k) {
    const Pose2 p = testing::random_pose(scene, rng, 0.05);
    const V centre = origin + c.cell * (((p.translation() - origin) / c.cell).array().floor() + 0.5).matrix();
    const double bin = 2.0 * std::numbers::pi / c.heading_bins;
    const double heading = -std::numbers::pi + (std::floor((p.theta + std::numbers::pi) / bin) + 0.5) * bin;
    const Pose2 sensor{centre.x(), centre.y(), heading};
    const std::optional<Prediction> echo = first_echo(table.scene(), sensor, model);
    const std::optional<double> expected = table.expected_range(sensor);
    ASSERT_EQ(echo.has_value(), expected.has_value()) << centre.transpose() << " " << heading;
    if (echo) {
      EXPECT_NEAR(*expected, echo->range, 1e-9);
      ++echoes;
    } else {
      ++silent;
    }
  }
  EXPECT_GT(echoes, 1000);
  EXPECT_GT(silent, 100);
}

// With a cone per target type, the table's target is the nearest one Scene::predict finds
// visible under its type's cone.
TEST(MclMap, PerTypeConesPickTheNearestVisibleTargetOfEachCone) {
  const testing::TestScene scene = testing::gallery();
  MclMapConfig c;
  c.sensor = SensorModel::polaroid();  // 30, 40, 15 and 30 degrees
  const MclMap table(scene.map, c);
  const V origin = table.scene().bounds().min();
  std::mt19937_64 rng(6);
  int echoes = 0;
  for (int k = 0; k < 1000; ++k) {
    const Pose2 p = testing::random_pose(scene, rng, 0.05);
    const V centre = origin + c.cell * (((p.translation() - origin) / c.cell).array().floor() + 0.5).matrix();
    const double bin = 2.0 * std::numbers::pi / c.heading_bins;
    const Pose2 sensor{centre.x(), centre.y(),
                       -std::numbers::pi + (std::floor((p.theta + std::numbers::pi) / bin) + 0.5) * bin};
    std::optional<double> nearest;
    for (int t = 0; t < static_cast<int>(table.scene().targets().size()); ++t) {
      const SonarModel model{c.cone(table.scene().targets()[t].type), c.min_range, c.max_range};
      const Prediction pr = table.scene().predict(sensor, t, model);
      if (pr.visible() && (!nearest || pr.range < *nearest)) nearest = pr.range;
    }
    const std::optional<double> expected = table.expected_range(sensor);
    ASSERT_EQ(nearest.has_value(), expected.has_value());
    if (nearest) {
      EXPECT_NEAR(*expected, *nearest, 1e-9);
    }
    echoes += nearest.has_value();
  }
  EXPECT_GT(echoes, 300);
}

// Walls that do not close (a map extracted from scans): the free space is the cells clear of
// them and near one, and the table answers there.
TEST(MclMap, OpenWallsLeaveTheCellsClearOfThemFree) {
  FeatureMap open{"open",
                  {{Target::plane(V(0, 0), V(6, 0)), {}},
                   {Target::plane(V(0, 2), V(6, 2)), {}},
                   {Target::plane(V(0, -6), V(6, -6)), {}}}};
  MclMapConfig c;
  c.min_range = 0.15;
  const MclMap table(open, c);
  EXPECT_TRUE(table.free(V(3.0, 1.0)));
  EXPECT_FALSE(table.free(V(3.0, 0.1)));   // within robot_radius of a wall
  EXPECT_TRUE(table.free(V(3.0, -1.0)));   // behind a wall: an open map has no inside
  EXPECT_FALSE(table.free(V(3.0, -3.0)));  // beyond open_reach of every wall
  const std::optional<double> down = table.expected_range(Pose2{3.0, 1.0, -std::numbers::pi / 2});
  ASSERT_TRUE(down.has_value());
  EXPECT_NEAR(*down, 1.0, 1e-9);
  EXPECT_FALSE(table.expected_range(Pose2{3.0, 1.0, 0.0}).has_value());  // along the walls: no echo
}

// A map that carries its free space (an occupancy grid's free cells): the robot can be only
// there, clear of the walls, and the uniform start draws only from there.
TEST(MclMap, AMapsOwnFreeSpaceIsWhereTheRobotCanBe) {
  FeatureMap open{"open",
                  {{Target::plane(V(0, 0), V(6, 0)), {}},
                   {Target::plane(V(0, 2), V(6, 2)), {}},
                   {Target::plane(V(0, -6), V(6, -6)), {}}}};
  // Free: the strip between the first two walls, x in [0, 4) (0.1 m cells from (0, 0)).
  open.free_space = Ground(Pose2{}, 0.1, 40, 20, std::vector<GroundCell>(800, GroundCell::Free));
  MclMapConfig c;
  c.min_range = 0.15;
  const MclMap table(open, c);
  EXPECT_TRUE(table.free(V(3.0, 1.0)));
  EXPECT_FALSE(table.free(V(5.0, 1.0)));   // beyond the map's free space
  EXPECT_FALSE(table.free(V(3.0, 0.1)));   // within robot_radius of a wall
  EXPECT_FALSE(table.free(V(3.0, -1.0)));  // behind a wall, where the open-map rule would allow it
  std::mt19937_64 rng(5);
  for (int k = 0; k < 500; ++k) {
    const Pose2 p = table.sample_free_pose(rng);
    ASSERT_TRUE(open.free_space.holds(p.translation())) << p.x << ", " << p.y;
  }
}

using testing::l_room_drive;
MclConfig drive_config(const SonarLog& log) { return testing::l_room_mcl_config(log); }

TEST(Mcl, ConvergesToTheTruthOnADrive) {
  const SonarLog log = l_room_drive();
  ASSERT_GT(log.frames.size(), 40u);
  const MonteCarloLocalizer mcl(testing::l_room().map, drive_config(log));
  const int last = 39;
  const MclResult r = mcl.localize(log, 0, last);
  ASSERT_FALSE(r.result.solutions.empty());
  const Pose2 truth = *log.frames[last].truth, best = r.result.solutions[0].pose;
  EXPECT_LT(std::hypot(best.x - truth.x, best.y - truth.y), 0.2) << best.x << " " << best.y;
  EXPECT_LT(std::abs(wrap_angle(best.theta - truth.theta)), 5 * kDeg) << best.theta;
  EXPECT_GT(r.result.solutions[0].cluster_size, 10000);  // most of the particles agree
  EXPECT_EQ(r.particle_updates, 40LL * 20000);
}

TEST(Mcl, KldSamplingShrinksTheSetOnceConverged) {
  const SonarLog log = l_room_drive();
  MclConfig c = drive_config(log);
  c.kld = true;
  const MonteCarloLocalizer mcl(testing::l_room().map, c);
  const MclResult r = mcl.localize(log, 0, 39);
  ASSERT_FALSE(r.result.solutions.empty());
  const Pose2 truth = *log.frames[39].truth, best = r.result.solutions[0].pose;
  EXPECT_LT(std::hypot(best.x - truth.x, best.y - truth.y), 0.2);
  EXPECT_LT(r.particle_updates, 40LL * 20000 / 2);
}

TEST(Mcl, DeterministicForASeedWhateverTheThreads) {
  const SonarLog log = l_room_drive();
  MclConfig c = drive_config(log);
  c.particles = 5000;
  const MclResult a = MonteCarloLocalizer(testing::l_room().map, c).localize(log, 5, 20);
  c.threads = 2;
  const MclResult b = MonteCarloLocalizer(testing::l_room().map, c).localize(log, 5, 20);
  ASSERT_EQ(a.result.solutions.size(), b.result.solutions.size());
  for (std::size_t k = 0; k < a.result.solutions.size(); ++k) {
    EXPECT_EQ(a.result.solutions[k].pose.x, b.result.solutions[k].pose.x);
    EXPECT_EQ(a.result.solutions[k].pose.theta, b.result.solutions[k].pose.theta);
    EXPECT_EQ(a.result.solutions[k].cluster_size, b.result.solutions[k].cluster_size);
  }
  c.seed = 10;
  const MclResult other = MonteCarloLocalizer(testing::l_room().map, c).localize(log, 5, 20);
  ASSERT_FALSE(other.result.solutions.empty());
  EXPECT_NE(other.result.solutions[0].pose.x, a.result.solutions[0].pose.x);
}

TEST(Mcl, RejectsBadConfigsAndFrames) {
  const testing::TestScene scene = testing::l_room();
  MclConfig c;
  c.z_hit = 0.9;  // weights no longer sum to 1
  EXPECT_THROW(MonteCarloLocalizer(scene.map, c), ConfigError);
  c = MclConfig{};
  c.particles = 0;
  EXPECT_THROW(MonteCarloLocalizer(scene.map, c), ConfigError);
  c = MclConfig{};
  c.particles = 100;
  const MonteCarloLocalizer mcl(scene.map, c);
  const SonarLog log = l_room_drive();
  EXPECT_THROW(mcl.localize(log, 3, 2), InputError);
  EXPECT_THROW(mcl.localize(log, 0, static_cast<int>(log.frames.size())), InputError);
}

}  // namespace
}  // namespace echoloc
