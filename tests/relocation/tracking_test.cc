// Steps 3-4 around a known pose (relocation/tracking.h): the odometry model's covariance, and a
// frame's update and likelihood at seeded random poses of a shipped environment.
#include "relocation/tracking.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "data/rings.h"
#include "data/simulator.h"
#include "geometry/errors.h"
#include "maps/free_space.h"
#include "support/datasets.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

TEST(Tracking, AStraightStepGrowsTheCovarianceByTheOdometryModel) {
  OdometryConfig o;
  PoseBelief b;  // exact
  const PoseBelief p = predict(b, {2.0, 0.0, 0.0}, o);
  EXPECT_NEAR(p.pose.x, 2.0, 1e-12);
  const double along = o.translation_sigma * o.translation_sigma * 2.0 + std::pow(o.translation_scale * 2.0, 2);
  const double heading =
      o.heading_sigma_per_metre * o.heading_sigma_per_metre * 2.0 + std::pow(o.curvature_bias * 2.0, 2);
  EXPECT_NEAR(p.cov(0, 0), along, 1e-7);
  EXPECT_NEAR(p.cov(2, 2), heading, 1e-7);
  EXPECT_NEAR(p.cov(1, 1), heading * 4.0 / 3.0, 1e-7);  // the heading's error bends the step sideways
  // An uncertain heading moves the end of a step sideways: the covariance carries it (F).
  PoseBelief turned;
  turned.cov(2, 2) = 0.01;
  const PoseBelief q = predict(turned, {1.0, 0.0, 0.0}, OdometryConfig::perfect());
  EXPECT_NEAR(q.cov(1, 1), 0.01, 1e-6);
  EXPECT_NEAR(q.cov(1, 2), 0.01, 1e-6);
}

// Ideal scans in building5 at seeded random free poses.
struct Scan {
  Pose2 truth;
  std::vector<double> ranges;
};

std::vector<Scan> scans(const testing::Dataset& d, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  const Scene scene = make_scene(d.map);
  SimulatorConfig sim = SimulatorConfig::ideal();
  sim.dropout = 0.0;
  std::vector<Scan> out;
  for (int i = 0; i < count; ++i) {
    Scan s{random_free_pose(d.map, rng), {}};
    for (const auto& r : simulate_scan(scene, ring_b21(), s.truth, sim, rng))
      s.ranges.push_back(r ? *r : std::numeric_limits<double>::quiet_NaN());
    out.push_back(std::move(s));
  }
  return out;
}

// Building5 with a B21 ring and the tracker's beam model at the log's range limit.
struct Building5 {
  testing::Dataset d = testing::shipped_dataset("building5", "scans");
  Scene scene = make_scene(d.map);
  std::vector<Pose2> ring = ring_b21();
  BeamModel model = [&] {
    BeamModel m;
    m.max_range = d.log.max_range;
    return m;
  }();
};

TEST(Tracking, AnUpdateFromAPerturbedPriorMovesTowardsTheTruth) {
  const Building5 b;
  const testing::Dataset& d = b.d;
  const Scene& scene = b.scene;
  const std::vector<Pose2>& ring = b.ring;
  const BeamModel& model = b.model;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> xy(0.0, 0.08), th(0.0, 0.03);
  int closer = 0, n = 0;
  double before = 0, after = 0;
  for (const Scan& s : scans(d, 40, 3)) {
    PoseBelief prior;
    prior.pose = {s.truth.x + xy(rng), s.truth.y + xy(rng), s.truth.theta + th(rng)};
    prior.cov = Eigen::Vector3d(0.1 * 0.1, 0.1 * 0.1, 0.04 * 0.04).asDiagonal();
    const FrameUpdate u = update(scene, prior, {ring, s.ranges}, model);
    if (u.matched < 4) continue;
    ++n;
    const double e0 = std::hypot(prior.pose.x - s.truth.x, prior.pose.y - s.truth.y);
    const double e1 = std::hypot(u.posterior.pose.x - s.truth.x, u.posterior.pose.y - s.truth.y);
    before += e0;
    after += e1;
    closer += e1 < e0;
    EXPECT_LT(u.posterior.cov.trace(), prior.cov.trace());
  }
  ASSERT_GE(n, 25);
  EXPECT_GE(closer, 0.85 * n);
  EXPECT_LT(after, 0.4 * before);
}

TEST(Tracking, TheTruthExplainsAFrameBetterThanAPlaceAMetreAway) {
  const Building5 b;
  const testing::Dataset& d = b.d;
  const Scene& scene = b.scene;
  const std::vector<Pose2>& ring = b.ring;
  const BeamModel& model = b.model;
  int better = 0, n = 0;
  for (const Scan& s : scans(d, 40, 11)) {
    PoseBelief at;
    at.pose = s.truth;
    at.cov = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.02 * 0.02).asDiagonal();
    PoseBelief off = at;
    off.pose.x += 1.0;
    const FrameUpdate right = update(scene, at, {ring, s.ranges}, model);
    const FrameUpdate wrong = update(scene, off, {ring, s.ranges}, model);
    EXPECT_DOUBLE_EQ(right.log_null, wrong.log_null);  // "all clutter" does not depend on the pose
    ++n;
    better += right.log_likelihood > wrong.log_likelihood;
  }
  EXPECT_GE(better, 0.95 * n);
}

// The fit a frame is expected to give at the right place (FrameUpdate::expected_fit) is what
// pipeline/track.h's search test measures a lock against: at the truth, windows of 6 frames of
// the realistic sonar seldom fall 2 deviations short of it; 0.5 m and 10 deg away they often do.
TEST(Tracking, TheRightPlaceFitsAsTheModelExpectsAndAPlaceHalfAMetreAwayFallsShort) {
  const Building5 b;
  std::mt19937_64 rng(5);
  const Scene& scene = b.scene;
  SimulatorConfig sim = SimulatorConfig::realistic();
  struct Sums {
    double fit = 0, expected = 0, variance = 0;
    void add(const FrameUpdate& u) {
      fit += u.log_likelihood - u.log_null;
      expected += u.expected_fit;
      variance += u.expected_fit_var;
    }
    double shortfall() const { return variance > 0 ? (expected - fit) / std::sqrt(variance) : 0.0; }
  };
  int windows = 0, right_short = 0, off_short = 0;
  for (int w = 0; w < 60; ++w) {
    Sums right, off;
    for (int k = 0; k < 6; ++k) {
      const Pose2 truth = random_free_pose(b.d.map, rng);
      std::vector<double> ranges;
      for (const auto& r : simulate_scan(scene, b.ring, truth, sim, rng))
        ranges.push_back(r ? *r : std::numeric_limits<double>::quiet_NaN());
      PoseBelief at;
      at.pose = truth;
      at.cov = Eigen::Vector3d(0.03 * 0.03, 0.03 * 0.03, 0.02 * 0.02).asDiagonal();
      PoseBelief slid = at;
      slid.pose = truth.compose({0.5, 0.0, 10.0 * std::numbers::pi / 180.0});
      right.add(update(scene, at, {b.ring, ranges}, b.model));
      off.add(update(scene, slid, {b.ring, ranges}, b.model));
    }
    ++windows;
    right_short += right.shortfall() > 2.0;
    off_short += off.shortfall() > 2.0;
  }
  std::printf("[ measured ] 6-frame windows 2 deviations short: %d of %d at the truth, %d 0.5 m / 10 deg away\n",
              right_short, windows, off_short);
  EXPECT_LE(right_short, 0.05 * windows);
  EXPECT_GE(off_short, 0.8 * windows);
}

// Returns from one wall share its map error (relocation/tracking.h): however many sonars hear
// two facing walls, the pose across them is no surer than the walls' map error allows
// (sigma_m^2 / 2, with the prior's information). Counted as independent, the 24 returns here
// would claim a fifth of that variance.
TEST(Tracking, ManyReturnsFromOneWallAreNoSurerThanTheWallsMapError) {
  FeatureMap walls = testing::rectangle_room(5.0, 3.5).map;  // its four walls, not their corners
  std::erase_if(walls.features, [](const Feature& f) { return f.target.type != TargetType::Plane; });
  ASSERT_EQ(walls.features.size(), 4u);
  const Scene scene = make_scene(walls);
  // Twelve sonars facing each of the walls x = 0 and x = 5, a few centimetres apart.
  std::vector<Pose2> ring;
  for (int i = 0; i < 12; ++i) {
    ring.push_back({0.1, -0.11 + 0.02 * i, 0.0});
    ring.push_back({-0.1, -0.11 + 0.02 * i, std::numbers::pi});
  }
  std::mt19937_64 rng(3);
  SimulatorConfig sim = SimulatorConfig::ideal();
  sim.dropout = 0.0;
  const Pose2 truth{2.5, 1.75, 0.0};
  std::vector<double> ranges;
  for (const auto& r : simulate_scan(scene, ring, truth, sim, rng))
    ranges.push_back(r ? *r : std::numeric_limits<double>::quiet_NaN());
  BeamModel model;
  PoseBelief prior;
  prior.pose = truth;
  prior.cov = Eigen::Vector3d(0.2 * 0.2, 0.2 * 0.2, 0.05 * 0.05).asDiagonal();
  const FrameUpdate u = update(scene, prior, {ring, ranges}, model);
  ASSERT_EQ(u.matched, 24);
  const double m2 = model.map_sigma * model.map_sigma;
  const double bound = 1.0 / (1.0 / prior.cov(0, 0) + 2.0 / m2);  // two walls, each one sigma_m
  EXPECT_GE(u.posterior.cov(0, 0), bound * (1.0 - 1e-6));
  EXPECT_LE(u.posterior.cov(0, 0), 1.5 * bound);
}

TEST(Tracking, ABadBeamModelIsRefused) {
  BeamModel m;
  m.cone[0] = 0.0;
  EXPECT_THROW(m.validate(), ConfigError);
  m = {};
  m.detection[2] = 1.0;  // a certain detection would make every miss impossible
  EXPECT_THROW(m.validate(), ConfigError);
  m = {};
  m.clutter = 0.0;
  EXPECT_THROW(m.validate(), ConfigError);
}

}  // namespace
}  // namespace echoloc
