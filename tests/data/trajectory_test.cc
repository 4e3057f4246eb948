#include "data/trajectory.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "data/observations.h"
#include "data/rings.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
constexpr double kDeg = std::numbers::pi / 180.0;

// Odometry relative to its start, expressed like the truth relative to its start.
Pose2 relative(const Pose2& start, const Pose2& p) { return start.inverse().compose(p); }

TEST(DrivePath, FramesAlongThePolylineAtTheSpacingWithHeadingAlongThePath) {
  const std::vector<V> w{V(1, 1), V(4, 1), V(4, 3)};
  const Trajectory t = drive_path(w);
  ASSERT_EQ(t.poses.size(), t.times.size());
  EXPECT_EQ(t.poses.front().x, 1.0);
  EXPECT_EQ(t.poses.front().theta, 0.0);
  EXPECT_NEAR(t.poses.back().x, 4.0, 1e-12);
  EXPECT_NEAR(t.poses.back().y, 3.0, 1e-12);
  EXPECT_NEAR(t.poses.back().theta, 90 * kDeg, 1e-12);
  int turning = 0;
  for (std::size_t k = 1; k < t.poses.size(); ++k) {
    const Pose2 &a = t.poses[k - 1], &b = t.poses[k];
    const double d = std::hypot(b.x - a.x, b.y - a.y);
    EXPECT_LE(d, 0.15 + 1e-12);
    EXPECT_GT(t.times[k], t.times[k - 1]);
    if (d < 1e-12) {  // turning in place at (4, 1)
      ++turning;
      EXPECT_LE(std::abs(wrap_angle(b.theta - a.theta)), 15 * kDeg + 1e-12);
      EXPECT_NEAR(b.x, 4.0, 1e-12);
    } else {
      EXPECT_NEAR(b.theta, std::atan2(b.y - a.y, b.x - a.x), 1e-9);
      EXPECT_GT(d, 0.13);
    }
  }
  EXPECT_EQ(turning, 6);  // 90 degrees in 15-degree steps
  // 3 m at 0.15 m a frame, 2 m likewise, 6 turning frames, and the start.
  EXPECT_EQ(t.poses.size(), 1u + 20u + 6u + 14u);
  EXPECT_THROW(drive_path(std::vector<V>{V(0, 0)}), ConfigError);
  EXPECT_THROW(drive_path(std::vector<V>{V(0, 0), V(0, 0)}), ConfigError);
}

TEST(Odometry, IntegratesToTheTruthWhenNoiseIsZero) {
  const std::vector<V> w{V(1, 1), V(6, 1), V(6, 3), V(2, 3.5), V(1.5, 1.5)};
  const Trajectory t = drive_path(w);
  std::mt19937_64 rng(1);
  OdometryConfig c = OdometryConfig::perfect();
  c.start_at_truth = true;
  const std::vector<Pose2> odom = integrate_odometry(t.poses, c, rng);
  ASSERT_EQ(odom.size(), t.poses.size());
  for (std::size_t k = 0; k < odom.size(); ++k) {
    EXPECT_NEAR(odom[k].x, t.poses[k].x, 1e-9);
    EXPECT_NEAR(odom[k].y, t.poses[k].y, 1e-9);
    EXPECT_NEAR(wrap_angle(odom[k].theta - t.poses[k].theta), 0.0, 1e-9);
  }
  // Starting at the origin instead: the same motion relative to the start.
  c.start_at_truth = false;
  const std::vector<Pose2> from_origin = integrate_odometry(t.poses, c, rng);
  EXPECT_EQ(from_origin[0].x, 0.0);
  const Pose2 r = relative(t.poses.front(), t.poses.back());
  EXPECT_NEAR(from_origin.back().x, r.x, 1e-9);
  EXPECT_NEAR(from_origin.back().y, r.y, 1e-9);
  EXPECT_NEAR(wrap_angle(from_origin.back().theta - r.theta), 0.0, 1e-9);
  // Driving backwards is handled as a negative distance.
  const std::vector<Pose2> back{{0, 0, 0}, {-0.1, 0.0, 0.0}, {-0.2, 0.01, 0.05}};
  const auto ob = integrate_odometry(back, c, rng);
  EXPECT_NEAR(ob[2].x, -0.2, 1e-12);
  EXPECT_NEAR(ob[2].y, 0.01, 1e-12);
  EXPECT_NEAR(ob[2].theta, 0.05, 1e-12);
}

// Mean final position error (odometry vs truth, both relative to the start) over seeded runs.
double mean_final_error(double length, const OdometryConfig& c) {
  const Trajectory t = drive_path(std::vector<V>{V(0, 0), V(length, 0)});
  double sum = 0.0;
  const int runs = 300;
  for (int s = 0; s < runs; ++s) {
    std::mt19937_64 rng(1000 + s);
    const auto odom = integrate_odometry(t.poses, c, rng);
    const Pose2 truth = relative(t.poses.front(), t.poses.back());
    sum += std::hypot(odom.back().x - truth.x, odom.back().y - truth.y);
  }
  return sum / runs;
}

TEST(Odometry, DriftGrowsWithDistance) {
  const OdometryConfig c;  // the documented defaults
  const double short_run = mean_final_error(2.0, c), long_run = mean_final_error(10.0, c);
  EXPECT_GT(long_run, 2.0 * short_run) << short_run << " vs " << long_run;
  EXPECT_GT(short_run, 0.005);
  EXPECT_LT(long_run, 0.5);  // a few centimetres per metre, not metres
  // Random part alone: std of the distance error is translation_sigma * sqrt(L), independent
  // of the frame spacing.
  OdometryConfig random = OdometryConfig::perfect();
  random.translation_sigma = 0.02;
  for (double spacing : {0.05, 0.3}) {
    PathConfig p;
    p.spacing = spacing;
    const Trajectory t = drive_path(std::vector<V>{V(0, 0), V(4, 0)}, p);
    double sq = 0.0;
    const int runs = 2000;
    for (int s = 0; s < runs; ++s) {
      std::mt19937_64 rng(s);
      const double e = integrate_odometry(t.poses, random, rng).back().x - 4.0;
      sq += e * e;
    }
    EXPECT_NEAR(std::sqrt(sq / runs), 0.02 * 2.0, 0.004) << "spacing " << spacing;
  }
  // Systematic part alone: a 1 % distance scale error gives 1 % of the distance.
  OdometryConfig scale = OdometryConfig::perfect();
  scale.translation_scale = 0.01;
  std::mt19937_64 rng(0);
  const Trajectory t = drive_path(std::vector<V>{V(0, 0), V(5, 0)});
  EXPECT_NEAR(integrate_odometry(t.poses, scale, rng).back().x, 5.05, 1e-9);
}

TEST(SimulateTrajectory, LogHasOdometryRangesTruthAndIncreasingTime) {
  const testing::TestScene ts = testing::l_room();
  const Scene scene = make_scene(ts.map);
  const std::vector<V> w{V(1, 1), V(7, 1), V(7, 3), V(3, 3), V(3, 6)};
  const Trajectory truth = drive_path(w);
  SimulatorConfig sim = SimulatorConfig::realistic();
  std::mt19937_64 people(3);
  sim.clutter = scatter_people(6, ts.free, people, &scene, w);
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(17);
  const SonarLog log = simulate_trajectory(scene, ring, truth, sim, OdometryConfig{}, rng);
  ASSERT_EQ(log.frames.size(), truth.poses.size());
  EXPECT_EQ(log.sensors.size(), ring.size());
  EXPECT_EQ(log.min_range, sim.model.min_range);
  EXPECT_EQ(log.max_range, sim.model.max_range);
  int echoes = 0;
  for (std::size_t k = 0; k < log.frames.size(); ++k) {
    const Frame& f = log.frames[k];
    ASSERT_TRUE(f.truth);
    EXPECT_EQ(f.truth->x, truth.poses[k].x);
    EXPECT_EQ(f.ranges.size(), ring.size());
    if (k > 0) {
      EXPECT_GT(f.t, log.frames[k - 1].t);
    }
    for (const auto& r : f.ranges) echoes += r.has_value();
  }
  EXPECT_GT(echoes, static_cast<int>(log.frames.size()) * 4);
  EXPECT_EQ(log.frames[0].odom.x, 0.0);
  // Odometry drifted, but not absurdly.
  const Pose2 r = relative(truth.poses.front(), truth.poses.back());
  const double err = std::hypot(log.frames.back().odom.x - r.x, log.frames.back().odom.y - r.y);
  EXPECT_GT(err, 0.0);
  EXPECT_LT(err, 1.0);
  // A valid echoloc-log/1 that observations() accepts.
  const SonarLog back = parse_log(to_json(log), "simulated");
  EXPECT_EQ(back.frames.size(), log.frames.size());
  EXPECT_FALSE(observations(back, 0, static_cast<int>(back.frames.size()) - 1).empty());
}

TEST(SimulateTrajectory, SameSeedIdenticalLogDifferentSeedDifferent) {
  const testing::TestScene ts = testing::corridor();
  const Scene scene = make_scene(ts.map);
  const Trajectory truth = drive_path(std::vector<V>{V(0.8, 1.1), V(12.0, 1.1)});
  SimulatorConfig sim = SimulatorConfig::realistic();
  std::mt19937_64 people(1);
  sim.clutter = scatter_people(4, ts.free, people, &scene, std::vector<V>{V(0.8, 1.1), V(12.0, 1.1)});
  const std::vector<Pose2> ring = ring_pioneer();
  auto run = [&](unsigned seed) {
    std::mt19937_64 rng(seed);
    return to_json(simulate_trajectory(scene, ring, truth, sim, OdometryConfig{}, rng));
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
  // The span overload times frames the same way drive_path does.
  std::mt19937_64 a(5), b(5);
  EXPECT_EQ(to_json(simulate_trajectory(scene, ring, truth, sim, OdometryConfig{}, a)),
            to_json(simulate_trajectory(scene, ring, std::span<const Pose2>(truth.poses), sim, OdometryConfig{}, b)));
}

}  // namespace
}  // namespace echoloc
