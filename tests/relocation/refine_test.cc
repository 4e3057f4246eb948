// Step 4 of Algorithm 1: the least-squares residuals (relocation/refine.h) and refine_pose.
#include "relocation/refine.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "data/observations.h"
#include "data/rings.h"
#include "geometry/scene.h"
#include "geometry/sonar_model.h"
#include "relocation/stacked_cost.h"
#include "support/jacobians.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------- Jacobians

// The echo of one return of the sensor mounted at `mount`.
Echo echo_of(const Pose2& mount, double range) {
  const std::vector<Observation> obs{{mount, range, 0, 0, 0.0}};
  return make_echoes(obs, 0.0, 1e9).at(0);
}

// Residual targets of the three kinds, as heard from around (5, 5).
std::vector<std::pair<const char*, ResidualTarget>> residual_targets() {
  const V from(5, 5);
  return {{"plane", residual_target(Target::plane(V(0, 1), V(10, 3)), from)},
          {"point", residual_target(Target::corner(V(7.5, 8.0)), from)},
          {"cylinder", residual_target(Target::cylinder(V(2.0, 6.5), 0.4), from)}};
}

TEST(ResidualTarget, PicksTheFaceTowardsTheSensor) {
  const Target wall = Target::plane(V(0, 0), V(4, 0));
  const ResidualTarget above = residual_target(wall, V(1, 2)), below = residual_target(wall, V(1, -2));
  EXPECT_TRUE(above.plane);
  EXPECT_NEAR(above.n.y(), 1.0, 1e-12);
  EXPECT_NEAR(below.n.y(), -1.0, 1e-12);
  const ResidualTarget c = residual_target(Target::cylinder(V(1, 2), 0.5), V(0, 0));
  EXPECT_FALSE(c.plane);
  EXPECT_DOUBLE_EQ(c.radius, 0.5);
  EXPECT_EQ(c.q, V(1, 2));
  EXPECT_DOUBLE_EQ(residual_target(Target::edge(V(1, 2)), V(0, 0)).radius, 0.0);
}

TEST(RangeCost, ResidualIsRangeMinusPrediction) {
  const std::vector<Pose2> ring = ring_b21();
  const Pose2 robot{5.0, 5.0, 0.3};
  for (const auto& [what, t] : residual_targets()) {
    const Echo e = echo_of(ring[5], 2.0);
    const V p = robot.transform(e.s);
    const double predicted = t.plane ? t.n.dot(p) - t.c : (p - t.q).norm() - t.radius;
    double r = 0, x[3] = {robot.x, robot.y, robot.theta};
    RangeCost(e, t, 0.02)(x, &r);
    EXPECT_NEAR(r, (2.0 - predicted) / 0.02, 1e-9) << what;
  }
}

TEST(RangeCost, AutoDiffJacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> xy(3.5, 6.5), th(-kPi, kPi), range(0.5, 4.0);
  const std::vector<Pose2> ring = ring_b21();
  std::uniform_int_distribution<int> sensor(0, static_cast<int>(ring.size()) - 1);
  for (const auto& [what, t] : residual_targets()) {
    for (int k = 0; k < 50; ++k) {
      const Echo e = echo_of(ring[sensor(rng)], range(rng));
      const double sigma = 0.02;
      const StackedCost<RangeCost, 1> cost({RangeCost(e, t, sigma)}, nullptr);
      const double x[3] = {xy(rng), xy(rng), th(rng)};
      testing::expect_jacobian_matches_central_differences(cost, x, what);
    }
  }
}

TEST(BearingCost, ResidualsAreBearingErrorAndConeExcess) {
  const double beta = 50 * kDeg, sigma = 1 * kDeg, bearing_sigma = 3 * kDeg;
  const ResidualTarget wall = residual_target(Target::plane(V(0, 0), V(10, 0)), V(5, 5));  // theta_t = -90
  const Echo e = echo_of({0.26, 0.0, 0.0}, 2.0);                                           // the forward sensor
  for (double off : {0.0, 10.0, -20.0, 30.0, -40.0}) {
    const double x[3] = {5.0, 5.0, -0.5 * kPi + off * kDeg};
    double r[2] = {0, 0};
    BearingCost(e, wall, beta, bearing_sigma, sigma)(x, r);
    EXPECT_NEAR(r[0], off * kDeg / bearing_sigma, 1e-9) << off;
    EXPECT_NEAR(r[1], std::max(0.0, std::abs(off) - 25.0) * kDeg / sigma, 1e-9) << off;
  }
}

TEST(BearingCost, AutoDiffJacobianMatchesCentralDifferencesAwayFromTheKink) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> xy(3.5, 6.5), th(-kPi, kPi), range(0.5, 4.0);
  const std::vector<Pose2> ring = ring_b21();
  std::uniform_int_distribution<int> sensor(0, static_cast<int>(ring.size()) - 1);
  const double beta = 50 * kDeg, sigma = 1 * kDeg, bearing_sigma = 3 * kDeg;
  for (const auto& [what, t] : residual_targets()) {
    int tested = 0, outside = 0;
    while (tested < 50) {
      const Echo e = echo_of(ring[sensor(rng)], range(rng));
      const double x[3] = {xy(rng), xy(rng), th(rng)};
      // Stay away from |e| = beta/2 (the cone term's kink) and e = +-pi (the wrap).
      double r[2];
      BearingCost(e, t, beta, bearing_sigma, sigma)(x, r);
      const double off = r[0] * bearing_sigma;
      if (std::abs(std::abs(off) - 0.5 * beta) < 0.02 || std::abs(off) > kPi - 0.02) continue;
      ++tested;
      outside += std::abs(off) > 0.5 * beta;
      const StackedCost<BearingCost, 2> cost({BearingCost(e, t, beta, bearing_sigma, sigma)}, nullptr);
      testing::expect_jacobian_matches_central_differences(cost, x, what);
    }
    EXPECT_GT(outside, 5) << what;  // both branches of the cone term were checked
    EXPECT_LT(outside, 50) << what;
  }
}

// ---------------------------------------------------------------- refine_pose

struct Scan {
  std::vector<Observation> obs;
  std::vector<Echo> echoes;
  std::vector<Match> matches;  // the true targets
};

// Exact B21 returns at `truth`: each sensor hears its nearest visible target (Eq. 3.2 with a
// 30-degree cone, within 10 m, not occluded).
Scan exact_scan(const Scene& scene, const Pose2& truth) {
  SonarModel model;
  model.beta = 30 * kDeg;
  model.min_range = 0.15;
  Scan scan;
  const std::vector<Pose2> ring = ring_b21();
  for (int i = 0; i < static_cast<int>(ring.size()); ++i) {
    std::optional<std::pair<double, int>> best;
    for (int t = 0; t < static_cast<int>(scene.targets().size()); ++t) {
      const Prediction p = scene.predict(truth.compose(ring[i]), t, model);
      if (p.visible() && (!best || p.range < best->first)) best = {p.range, t};
    }
    if (!best) continue;
    scan.matches.push_back({static_cast<int>(scan.obs.size()), best->second, 0.0});
    scan.obs.push_back({ring[i], best->first, 0, i, 0.0});
  }
  scan.echoes = make_echoes(scan.obs, 0.0, 10.0);
  return scan;
}

double position_error(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }
double heading_error(const Pose2& a, const Pose2& b) { return std::abs(wrap_angle(a.theta - b.theta)); }

// A perturbed start, 5 cm away in a random direction and 3 degrees off.
Pose2 perturbed(const Pose2& truth, std::mt19937_64& rng, int trial) {
  std::uniform_real_distribution<double> dir(-kPi, kPi);
  const double a = dir(rng);
  return {truth.x + 0.05 * std::cos(a), truth.y + 0.05 * std::sin(a), truth.theta + (trial % 2 ? 3.0 : -3.0) * kDeg};
}

// Sensors 0, 3, ..., 21 of a B21 ring each looking straight at a target (walls perpendicular
// to the axis, corners and cylinders on it): the bearing terms vanish at the truth with the
// range terms, so the truth is the exact minimum.
TEST(RefinePose, RecoversTheTruthWhenEverySensorFacesItsTarget) {
  const std::vector<Pose2> ring = ring_b21();
  const RelocationConfig config;
  std::mt19937_64 rng(5);
  for (const Pose2& truth : {Pose2{2.3, 1.1, 0.41}, Pose2{-3.0, 4.2, -2.2}, Pose2{0.5, 0.5, 3.0}}) {
    std::vector<Target> targets;
    std::vector<Observation> obs;
    std::vector<Match> matches;
    for (int k = 0; k < 8; ++k) {
      const int i = 3 * k;
      const Pose2 w = truth.compose(ring[i]);
      const double range = 1.5 + 0.2 * k;
      const V u(std::cos(w.theta), std::sin(w.theta)), d(-u.y(), u.x());
      const V foot = w.translation() + range * u;
      switch (k % 4) {
        case 0:
        case 2:
          targets.push_back(Target::plane(foot - 2.0 * d, foot + 2.0 * d, FreeSide::Left));
          break;
        case 1:
          targets.push_back(Target::corner(foot));
          break;
        case 3:
          targets.push_back(Target::cylinder(foot + 0.3 * u, 0.3));
          break;
      }
      ASSERT_NEAR(target_geometry(w.translation(), targets.back()).range, range, 1e-9);
      matches.push_back({k, k, 0.0});
      obs.push_back({ring[i], range, 0, i, 0.0});
    }
    const Scene scene(targets);
    const std::vector<Echo> echoes = make_echoes(obs, 0.0, 10.0);
    for (int trial = 0; trial < 4; ++trial) {
      const Refined r = refine_pose(scene, echoes, matches, perturbed(truth, rng, trial), config);
      EXPECT_LE(position_error(r.pose, truth), 0.01);
      EXPECT_LE(heading_error(r.pose, truth), 1.0 * kDeg);
      EXPECT_LT(r.rms, 1e-3);
    }
  }
}

// Exact B21 returns in the L-room. Ranges pin the position; the heading is pulled towards the
// cone centres by the bearing terms (refine.h: a return's bearing is taken as a measurement of
// theta_t with a beta/sqrt(12) spread), so with sensors that hear their targets off-axis the
// minimum is a few degrees from the true heading even for exact ranges. What must hold: the
// position within 1 cm, and the same minimum whether started from the truth or 5 cm / 3 deg off.
TEST(RefinePose, LRoomFromAPerturbedStart) {
  const testing::TestScene ts = testing::l_room();
  const Scene scene = make_scene(ts.map);
  RelocationConfig config;
  config.sensor = SensorModel::single(30 * kDeg);  // exact_scan's sonar: one 30-degree cone
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 100; ++trial) {
    const Pose2 truth = testing::random_pose(ts, rng);
    const Scan scan = exact_scan(scene, truth);
    ASSERT_GE(scan.matches.size(), 8u);
    const Refined r = refine_pose(scene, scan.echoes, scan.matches, perturbed(truth, rng, trial), config);
    const Refined from_truth = refine_pose(scene, scan.echoes, scan.matches, truth, config);
    EXPECT_LE(position_error(r.pose, truth), 0.01) << "trial " << trial;
    // (6 deg: the bearings weigh 1 / (30 / sqrt(12)) deg, the scan's cone, no longer the
    // thesis's 50: they pull harder towards the cone centres; 5.2 deg at worst.)
    EXPECT_LE(heading_error(r.pose, truth), 6.0 * kDeg) << "trial " << trial;
    EXPECT_LE(position_error(r.pose, from_truth.pose), 0.001) << "trial " << trial;
    EXPECT_LE(heading_error(r.pose, from_truth.pose), 0.05 * kDeg) << "trial " << trial;
    EXPECT_LT(r.rms, 0.01);
  }
}

// One extra return 0.5 m longer than its target's range (25 sigma) matched to that target.
TEST(RefinePose, HuberLossResistsAnOutlierMatch) {
  const testing::TestScene ts = testing::l_room();
  const Scene scene = make_scene(ts.map);
  RelocationConfig huber;
  huber.sensor = SensorModel::single(30 * kDeg);  // exact_scan's sonar
  huber.loss = RobustLoss::Huber;
  RelocationConfig plain = huber;
  plain.loss = RobustLoss::None;
  std::mt19937_64 rng(123);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose2 truth = testing::random_pose(ts, rng);
    Scan scan = exact_scan(scene, truth);
    ASSERT_GE(scan.matches.size(), 8u);
    Observation outlier = scan.obs[trial % scan.obs.size()];
    outlier.range += 0.5;
    const int target = scan.matches[trial % scan.obs.size()].target;
    scan.obs.push_back(outlier);
    scan.echoes = make_echoes(scan.obs, 0.0, 10.0);
    scan.matches.push_back({static_cast<int>(scan.obs.size()) - 1, target, 0.0});
    const Pose2 start = perturbed(truth, rng, trial);
    const Refined h = refine_pose(scene, scan.echoes, scan.matches, start, huber);
    const Refined p = refine_pose(scene, scan.echoes, scan.matches, start, plain);
    EXPECT_LE(position_error(h.pose, truth), 0.03) << "trial " << trial;
    EXPECT_LE(heading_error(h.pose, truth), 6.0 * kDeg) << "trial " << trial;
    // The robust loss is what keeps it there: plain least squares is dragged further.
    EXPECT_GT(position_error(p.pose, truth), position_error(h.pose, truth)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace echoloc
