// A segment as a short trajectory (relocation/trajectory.h): the odometry factor's derivatives,
// its sigmas against the odometry model's, and refinement of a drifted segment.
#include "relocation/trajectory.h"

#include <cmath>
#include <numbers>
#include <random>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "data/odometry.h"

namespace echoloc {
namespace {

constexpr double kPi = std::numbers::pi;

// The autodifferentiated factor against central differences, both blocks, at seeded random poses
// (headings across the wrap at +-pi included).
TEST(OdometryFactor, ItsJacobiansMatchNumericDerivatives) {
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> xy(-20.0, 20.0), yaw(-kPi, kPi), small(-0.3, 0.3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d cj(xy(rng) / 4, xy(rng) / 4), ck(xy(rng) / 4, xy(rng) / 4);
    const LinkSigma sigma{0.02, 0.01};
    const double base = trial % 5 == 0 ? kPi - 0.05 : yaw(rng);
    double xj[3] = {xy(rng), xy(rng), base};
    double xk[3] = {xj[0] + small(rng), xj[1] + small(rng), base + small(rng)};  // may cross +-pi
    ceres::AutoDiffCostFunction<OdometryFactor, 3, 3, 3> autodiff(new OdometryFactor(cj, ck, sigma));
    ceres::NumericDiffCostFunction<OdometryFactor, ceres::CENTRAL, 3, 3, 3> numeric(new OdometryFactor(cj, ck, sigma));
    const double* parameters[] = {xj, xk};
    double ra[3], rn[3], ja[2][9], jn[2][9];
    double* jas[] = {ja[0], ja[1]};
    double* jns[] = {jn[0], jn[1]};
    ASSERT_TRUE(autodiff.Evaluate(parameters, ra, jas));
    ASSERT_TRUE(numeric.Evaluate(parameters, rn, jns));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(ra[i], rn[i], 1e-12);
    for (int b = 0; b < 2; ++b)
      for (int i = 0; i < 9; ++i) EXPECT_NEAR(ja[b][i], jn[b][i], 1e-5 * (1.0 + std::abs(ja[b][i]))) << trial;
  }
}

TEST(OdometryFactor, IsZeroForAgreeingKeyframesAndTurnsAboutTheOlderCentre) {
  const Eigen::Vector2d cj(0.1, 0.0), ck(-3.0, 0.5);
  const LinkSigma sigma{0.01, 0.01};
  const OdometryFactor f(cj, ck, sigma);
  const double xj[3] = {4.0, -2.0, 0.7};
  double r[3];
  ASSERT_TRUE(f(xj, xj, r));
  for (double v : r) EXPECT_NEAR(v, 0.0, 1e-12);
  // The older keyframe turned by 0.02 rad about its own centre: the centres still agree, so only
  // the heading residual is left (0.02 / sigma).
  const Pose2 j{xj[0], xj[1], xj[2]};
  const Eigen::Vector2d centre = j.transform(ck);
  const double turn = 0.02;
  const Eigen::Rotation2Dd rot(xj[2] + turn);
  const Eigen::Vector2d P = centre - rot * ck;
  const double xk[3] = {P.x(), P.y(), xj[2] + turn};
  ASSERT_TRUE(f(xj, xk, r));
  EXPECT_NEAR(r[0], 0.0, 1e-9);
  EXPECT_NEAR(r[1], 0.0, 1e-9);
  EXPECT_NEAR(r[2], turn / sigma.heading, 1e-9);
}

TEST(CarriedSigma, GrowsAsTheOdometryModelSaysAndIsZeroForExactOdometry) {
  const OdometryConfig model;
  EXPECT_NEAR(carried_sigma(model, 1.0).position, 0.0125, 0.001);
  EXPECT_NEAR(carried_sigma(model, 10.0).position, 0.216, 0.01);
  EXPECT_NEAR(carried_sigma(model, 20.0).position, 0.66, 0.02);
  EXPECT_NEAR(carried_sigma(model, 4.0).heading, std::hypot(0.01 * 2.0, 0.002 * 4.0), 1e-12);
  EXPECT_EQ(carried_sigma(model, 0.0).position, 0.0);
  EXPECT_EQ(carried_sigma(OdometryConfig::perfect(), 30.0).position, 0.0);
}

// The links of a straight drive of D metres add up to the model's heading variance over D: the
// random walk and the systematic bias both.
TEST(TrajectoryLinkSigma, LinksOfAStraightDriveAddUpToTheModelsHeadingVariance) {
  const OdometryConfig model;
  for (const double D : {5.0, 20.0, 40.0}) {
    double heading = 0.0, position = 0.0;
    for (int k = 0; k < static_cast<int>(D); ++k) {
      const LinkSigma s = trajectory_link_sigma(model, 1.0, 0.0, D);
      heading += s.heading * s.heading;
      position += s.position * s.position;
    }
    EXPECT_NEAR(heading, std::pow(carried_sigma(model, D).heading, 2), 1e-12) << D;
    // Along-track: the random walk and the scale error of D metres.
    EXPECT_NEAR(position,
                model.translation_sigma * model.translation_sigma * D + std::pow(model.translation_scale * D, 2) +
                    D * model.heading_sigma_per_metre * model.heading_sigma_per_metre / 3.0,
                1e-12)
        << D;
  }
}

}  // namespace
}  // namespace echoloc
