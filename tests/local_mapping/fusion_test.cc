// Fusion of range circles into planes, points and circles (local_mapping/fusion.h).
#include "local_mapping/fusion.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace echoloc::fusion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const double kCosHalf = std::cos(25.0 * kDeg);

Ray ray(Eigen::Vector2d s, double axis, double range, double tolerance = 0.05) {
  return {s, {std::cos(axis), std::sin(axis)}, range, tolerance};
}

TEST(Fusion, ACommonTangentOfTwoCirclesIsTheWallTheyTouch) {
  // Wall y = 2 (normal +y); sensors below it, looking up.
  const Ray a = ray({0.0, 0.0}, 90 * kDeg, 2.0), b = ray({1.0, 0.3}, 80 * kDeg, 1.7);
  Line lines[2];
  ASSERT_EQ(common_tangents(a, b, lines), 2);
  int found = 0;
  for (const Line& l : lines) {
    EXPECT_NEAR(line_residual(l, a), 0.0, 1e-12);
    EXPECT_NEAR(line_residual(l, b), 0.0, 1e-12);
    if (std::abs(l.n.y() - 1.0) < 1e-9 && std::abs(l.c - 2.0) < 1e-9) ++found;
  }
  EXPECT_EQ(found, 1);
  EXPECT_TRUE(agrees(Line{{0.0, 1.0}, 2.0}, a, kCosHalf));
}

TEST(Fusion, CirclesTooDifferentInRadiusHaveNoCommonTangent) {
  const Ray a = ray({0.0, 0.0}, 0.0, 1.0), b = ray({0.2, 0.0}, 0.0, 2.0);  // |R_a - R_b| > |ab|
  Line lines[2];
  EXPECT_EQ(common_tangents(a, b, lines), 0);
}

TEST(Fusion, TheIntersectionOfTwoCirclesIsTheCornerTheyMeet) {
  const Eigen::Vector2d corner(3.0, 2.0);
  const Eigen::Vector2d sa(0.0, 0.0), sb(1.0, -0.2);
  const Ray a = ray(sa, std::atan2(2.0, 3.0), (corner - sa).norm()),
            b = ray(sb, std::atan2(2.2, 2.0), (corner - sb).norm());
  Eigen::Vector2d points[2];
  ASSERT_EQ(common_points(a, b, points), 2);
  const double nearest = std::min((points[0] - corner).norm(), (points[1] - corner).norm());
  EXPECT_LT(nearest, 1e-9);
  EXPECT_TRUE(point_in_cone(corner, a, kCosHalf));
  EXPECT_FALSE(point_in_cone(corner, ray(sa, -90 * kDeg, 1.0), kCosHalf));
}

TEST(Fusion, LeastSquaresRecoversAWallFromNoisyReturnsAlongADrive) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  const Line wall{Eigen::Vector2d(std::cos(80 * kDeg), std::sin(80 * kDeg)), 2.5};
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Ray> rays;
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector2d s(0.15 * k, 0.02 * k);
      rays.push_back(ray(s, 90 * kDeg + (k % 3 - 1) * 15 * kDeg, wall.c - wall.n.dot(s) + noise(rng), 0.03));
    }
    const LineFit fit = fit_line(rays, Line{{0.0, 1.0}, 2.0});  // start 10 deg and 0.5 m off
    EXPECT_NEAR(std::atan2(fit.line.n.y(), fit.line.n.x()), 80 * kDeg, 0.5 * kDeg);
    EXPECT_NEAR(fit.line.c, 2.5, 0.02);
    EXPECT_LT(fit.rms, 0.02);
    EXPECT_GT(fit.sigma_angle, 0.0);
    EXPECT_LT(fit.sigma_angle, 2.0 * kDeg);
  }
}

TEST(Fusion, GaussNewtonRecoversAPointAndACylinder) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  const Eigen::Vector2d centre(1.0, 2.0);
  for (const double radius : {0.0, 0.3}) {
    std::vector<Ray> rays;
    for (int k = 0; k < 12; ++k) {  // views over a 110 degree arc, 2 m from the centre
      const double a = (-145.0 + 10.0 * k) * kDeg;
      const Eigen::Vector2d s = centre + 2.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
      const Eigen::Vector2d to = centre - s;
      rays.push_back(ray(s, std::atan2(to.y(), to.x()), 2.0 - radius + noise(rng), 0.03));
    }
    const PointFit fit = fit_point(rays, centre + Eigen::Vector2d(0.2, -0.2), radius > 0.0, radius > 0.0 ? 0.05 : 0.0);
    EXPECT_LT((fit.p - centre).norm(), 0.03) << "radius " << radius;
    EXPECT_NEAR(fit.radius, radius, 0.03);
    EXPECT_LT(fit.rms, 0.02);
    EXPECT_GT(fit.covariance.trace(), 0.0);
  }
}

}  // namespace
}  // namespace echoloc::fusion
