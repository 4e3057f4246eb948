// One scan cut into structure (maps/scan_lines.h) and the fits under it (maps/fit.h), on
// synthetic laser scans: straight pieces and the corner between them, the free end of a wall
// at a doorway, a pillar as an arc, and the exact merging of line moments.
#include "maps/scan_lines.h"

#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "data/laser_points.h"
#include "geometry/errors.h"
#include "support/laser.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;

ScanPoints scan_of(const std::vector<Target>& world, const Pose2& pose, double sigma = 0.0) {
  std::mt19937_64 rng(5);
  const LaserScan scan = testing::laser_scan(world, pose, {.sigma = sigma}, &rng);
  return laser_points(scan, scan.pose, 0.05, 20.0);
}

TEST(Moments, MergedMomentsEqualTheMomentsOfTheUnion) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<V> all;
  for (int i = 0; i < 40; ++i) all.emplace_back(3.0 + n(rng), -2.0 + 0.2 * n(rng));
  Moments a = moments_of(std::span(all).first(15)), b = moments_of(std::span(all).subspan(15));
  a.merge(b);
  const Moments whole = moments_of(all);
  EXPECT_DOUBLE_EQ(a.n, whole.n);
  EXPECT_LT((a.mean - whole.mean).norm(), 1e-12);
  EXPECT_LT((a.scatter - whole.scatter).norm(), 1e-9);
}

TEST(Moments, FitsALineByTotalLeastSquares) {
  std::vector<V> p;
  for (int i = 0; i <= 10; ++i) p.emplace_back(i, 0.5 * i + (i % 2 ? 0.01 : -0.01));
  const Moments m = moments_of(p);
  const V d = m.direction();
  EXPECT_NEAR(std::abs(d.y() / d.x()), 0.5, 1e-3);
  EXPECT_NEAR(std::sqrt(m.mse()), 0.01 / std::sqrt(1.25), 1e-3);  // perpendicular, not vertical, residuals
}

TEST(FitCircle, RecoversCentreAndRadiusFromAnArc) {
  std::vector<V> p;
  for (int i = 0; i < 12; ++i) {
    const double a = -1.0 + 0.15 * i;
    p.push_back(V(2.0, 1.0) + 0.3 * V(std::cos(a), std::sin(a)));
  }
  const auto c = fit_circle(p);
  ASSERT_TRUE(c);
  EXPECT_LT((c->centre - V(2.0, 1.0)).norm(), 1e-6);
  EXPECT_NEAR(c->radius, 0.3, 1e-6);
  EXPECT_LT(c->rms, 1e-6);
  EXPECT_FALSE(fit_circle(std::vector<V>{V(0, 0), V(1, 1), V(2, 2), V(3, 3)}));  // collinear
}

TEST(SegmentScan, TwoWallsMeetingGiveTwoPiecesAndAConcaveCorner) {
  // The robot at (2, 2) faces the corner (5, 5) of walls x = 5 and y = 5.
  const std::vector<Target> world{Target::plane(V(5, -3), V(5, 5)), Target::plane(V(5, 5), V(-3, 5))};
  const auto clusters = segment_scan(scan_of(world, {2, 2, std::numbers::pi / 4}, 0.005));
  ASSERT_EQ(clusters.size(), 1u);
  ASSERT_EQ(clusters[0].pieces.size(), 2u);
  ASSERT_EQ(clusters[0].vertices.size(), 1u);
  EXPECT_TRUE(clusters[0].vertices[0].concave);
  EXPECT_LT((clusters[0].vertices[0].point - V(5, 5)).norm(), 0.03);
  EXPECT_FALSE(clusters[0].free_first || clusters[0].free_last);  // the walls run out of view
}

TEST(SegmentScan, AConvexCornerIsNotConcave) {
  // A box seen from outside, facing its corner (3, 0): two faces meeting convexly.
  const std::vector<Target> world{Target::plane(V(3, 0), V(5, 2)), Target::plane(V(3, 0), V(5, -2))};
  const auto clusters = segment_scan(scan_of(world, {0, 0, 0}));
  ASSERT_EQ(clusters.size(), 1u);
  ASSERT_EQ(clusters[0].vertices.size(), 1u);
  EXPECT_FALSE(clusters[0].vertices[0].concave);
  EXPECT_LT((clusters[0].vertices[0].point - V(3, 0)).norm(), 0.02);
}

TEST(SegmentScan, AWallEndingBeforeNothingHasAFreeEndThere) {
  // The wall y = 2 ends at x = 3; beyond it the beams return nothing.
  const std::vector<Target> world{Target::plane(V(-3, 2), V(3, 2))};
  const auto clusters = segment_scan(scan_of(world, {0, 0, 0}));
  ASSERT_EQ(clusters.size(), 1u);
  ASSERT_TRUE(clusters[0].free_first);  // beams run clockwise to counter-clockwise: x = 3 first
  EXPECT_FALSE(clusters[0].free_last);
  // Within half a beam step of the true end (1 degree at 3.6 m, 34 degrees off the wall: 6 cm).
  EXPECT_LT((*clusters[0].free_first - V(3, 2)).norm(), 0.06);
}

TEST(SegmentScan, APillarIsAnArcNotAWall) {
  const std::vector<Target> world{Target::cylinder(V(3, 0), 0.25)};
  const auto clusters = segment_scan(scan_of(world, {0, 0, 0}, 0.003));
  ASSERT_EQ(clusters.size(), 1u);
  ASSERT_TRUE(clusters[0].circle);
  EXPECT_TRUE(clusters[0].pieces.empty());
  EXPECT_LT((clusters[0].circle->centre - V(3, 0)).norm(), 0.02);
  EXPECT_NEAR(clusters[0].circle->radius, 0.25, 0.02);
}

TEST(SegmentScan, ADepthJumpStartsANewCluster) {
  // A near wall in front of a far one: two clusters; the near wall's ends are free.
  const std::vector<Target> world{Target::plane(V(2, -0.5), V(2, 0.5)), Target::plane(V(6, -4), V(6, 4))};
  const auto clusters = segment_scan(scan_of(world, {0, 0, 0}));
  ASSERT_EQ(clusters.size(), 3u);  // far wall, near wall, far wall
  EXPECT_TRUE(clusters[1].free_first && clusters[1].free_last);
  EXPECT_FALSE(clusters[0].free_last || clusters[2].free_first);  // the far wall is occluded there, not ending
}

TEST(SegmentScan, RejectsBadConfig) {
  ScanLinesConfig c;
  c.break_angle = 0.0;
  EXPECT_THROW(segment_scan({}, c), ConfigError);
  ScanPoints mismatched{{V(0, 0), V(1, 1)}, {V(1, 0), V(2, 0), V(3, 0)}, {}};
  EXPECT_THROW(segment_scan(mismatched), ConfigError);
}

}  // namespace
}  // namespace echoloc
