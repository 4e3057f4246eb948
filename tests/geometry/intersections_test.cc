// Line and circle position constraints (thesis Figs. 3-5 to 3-7) and their intersections.
#include "geometry/intersections.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace echoloc {
namespace {

using V = Eigen::Vector2d;

constexpr double kTol = 1e-9;

Line make_line(V n, double c) { return {n.normalized(), c}; }

double line_residual(const Line& l, const V& p) { return l.n.dot(p) - l.c; }
double circle_residual(const Circle& c, const V& p) { return (p - c.centre).norm() - c.radius; }

void expect_near(const V& p, const V& q, double tol = kTol) {
  EXPECT_NEAR(p.x(), q.x(), tol);
  EXPECT_NEAR(p.y(), q.y(), tol);
}

// True if some found point is within tol of q.
bool contains(const Intersections& x, const V& q, double tol = 1e-9) {
  for (int k = 0; k < x.count; ++k)
    if ((x.p[k] - q).norm() <= tol) return true;
  return false;
}

// ---------------------------------------------------------------- line-line

TEST(LineLine, AxisLinesMeetAtOnePoint) {
  const Line x2 = make_line(V(1, 0), 2.0);  // x = 2
  const Line y3 = make_line(V(0, 1), 3.0);  // y = 3
  const Intersections r = intersect(x2, y3);
  ASSERT_EQ(r.count, 1);
  expect_near(r.p[0], V(2, 3));
}

TEST(LineLine, SkewLinesPointLiesOnBoth) {
  const Line l1 = make_line(V(1, 1), 1.5);
  const Line l2 = make_line(V(-0.3, 1), -0.7);
  const Intersections r = intersect(l1, l2);
  ASSERT_EQ(r.count, 1);
  EXPECT_NEAR(line_residual(l1, r.p[0]), 0.0, kTol);
  EXPECT_NEAR(line_residual(l2, r.p[0]), 0.0, kTol);
}

TEST(LineLine, RandomNonParallelPairsMeetOnBoth) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), offset(-10, 10);
  for (int k = 0; k < 200; ++k) {
    const double a1 = angle(rng);
    const double a2 = a1 + 0.2 + std::fmod(std::abs(angle(rng)), std::numbers::pi - 0.4);  // not parallel
    const Line l1{V(std::cos(a1), std::sin(a1)), offset(rng)};
    const Line l2{V(std::cos(a2), std::sin(a2)), offset(rng)};
    const Intersections r = intersect(l1, l2);
    ASSERT_EQ(r.count, 1);
    EXPECT_NEAR(line_residual(l1, r.p[0]), 0.0, 1e-8);
    EXPECT_NEAR(line_residual(l2, r.p[0]), 0.0, 1e-8);
  }
}

TEST(LineLine, ParallelGivesNone) {
  const Line l1 = make_line(V(1, 2), 0.5);
  EXPECT_EQ(intersect(l1, make_line(V(1, 2), 3.0)).count, 0);    // distinct, same normal
  EXPECT_EQ(intersect(l1, make_line(V(-1, -2), 1.0)).count, 0);  // opposite normal
  EXPECT_EQ(intersect(l1, l1).count, 0);                         // coincident: unconstrained
}

// ---------------------------------------------------------------- line-circle

TEST(LineCircle, SecantGivesTwoPointsOnBoth) {
  const Line l = make_line(V(0, 1), 1.0);  // y = 1
  const Circle c{V(0, 0), 2.0};
  const Intersections r = intersect(l, c);
  ASSERT_EQ(r.count, 2);
  EXPECT_TRUE(contains(r, V(std::sqrt(3.0), 1)));
  EXPECT_TRUE(contains(r, V(-std::sqrt(3.0), 1)));
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(line_residual(l, r.p[k]), 0.0, kTol);
    EXPECT_NEAR(circle_residual(c, r.p[k]), 0.0, kTol);
  }
}

TEST(LineCircle, OffsetCircleAndSlantedLine) {
  const Line l = make_line(V(1, -2), 0.3);
  const Circle c{V(1.5, -0.5), 1.7};
  const Intersections r = intersect(l, c);
  ASSERT_EQ(r.count, 2);
  EXPECT_GT((r.p[0] - r.p[1]).norm(), 0.1);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(line_residual(l, r.p[k]), 0.0, kTol);
    EXPECT_NEAR(circle_residual(c, r.p[k]), 0.0, kTol);
  }
}

TEST(LineCircle, TangentGivesOnePoint) {
  const Line l = make_line(V(0, 1), 1.0);
  const Intersections r = intersect(l, Circle{V(3, 0), 1.0});
  ASSERT_EQ(r.count, 1);
  expect_near(r.p[0], V(3, 1));
}

TEST(LineCircle, MissGivesNone) {
  const Line l = make_line(V(0, 1), 1.0);
  EXPECT_EQ(intersect(l, Circle{V(0, 0), 0.5}).count, 0);
  EXPECT_EQ(intersect(l, Circle{V(0, 0), 0.5}, 0.4).count, 0);   // misses by 0.5 > slack
  EXPECT_EQ(intersect(l, Circle{V(0, 3), 1.0}, 0.99).count, 0);  // from the other side
}

TEST(LineCircle, NearMissWithinSlackGivesClosestApproach) {
  const Line l = make_line(V(0, 1), 1.0);
  // The circle stops 0.05 short of the line: the closest line point is the foot (2, 1).
  const Intersections r = intersect(l, Circle{V(2, 0), 0.95}, 0.06);
  ASSERT_EQ(r.count, 1);
  expect_near(r.p[0], V(2, 1));
  EXPECT_NEAR(line_residual(l, r.p[0]), 0.0, kTol);
  EXPECT_NEAR(std::abs(circle_residual(Circle{V(2, 0), 0.95}, r.p[0])), 0.05, kTol);
  // From above the line too.
  const Intersections above = intersect(l, Circle{V(-1, 2.5), 1.45}, 0.06);
  ASSERT_EQ(above.count, 1);
  expect_near(above.p[0], V(-1, 1));
}

// ---------------------------------------------------------------- circle-circle

TEST(CircleCircle, TwoPointsOnBoth) {
  const Circle c1{V(0, 0), 2.0}, c2{V(3, 0), 2.0};
  const Intersections r = intersect(c1, c2);
  ASSERT_EQ(r.count, 2);
  EXPECT_TRUE(contains(r, V(1.5, std::sqrt(1.75))));
  EXPECT_TRUE(contains(r, V(1.5, -std::sqrt(1.75))));
}

TEST(CircleCircle, RandomOverlappingPairsMeetOnBoth) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-5, 5), radius(0.5, 4.0);
  int tested = 0;
  while (tested < 200) {
    const Circle c1{V(coord(rng), coord(rng)), radius(rng)}, c2{V(coord(rng), coord(rng)), radius(rng)};
    const double d = (c1.centre - c2.centre).norm();
    if (d > c1.radius + c2.radius - 1e-3 || d < std::abs(c1.radius - c2.radius) + 1e-3) continue;
    ++tested;
    const Intersections r = intersect(c1, c2);
    ASSERT_EQ(r.count, 2);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(circle_residual(c1, r.p[k]), 0.0, 1e-8);
      EXPECT_NEAR(circle_residual(c2, r.p[k]), 0.0, 1e-8);
    }
  }
}

TEST(CircleCircle, ExternalTangentGivesOnePoint) {
  const Intersections r = intersect(Circle{V(0, 0), 1.0}, Circle{V(3, 0), 2.0});
  ASSERT_EQ(r.count, 1);
  expect_near(r.p[0], V(1, 0));
}

TEST(CircleCircle, InternalTangentGivesOnePoint) {
  const Intersections r = intersect(Circle{V(0, 0), 3.0}, Circle{V(0, 1), 2.0});
  ASSERT_EQ(r.count, 1);
  expect_near(r.p[0], V(0, 3));
  // The small circle first.
  const Intersections s = intersect(Circle{V(0, 1), 2.0}, Circle{V(0, 0), 3.0});
  ASSERT_EQ(s.count, 1);
  expect_near(s.p[0], V(0, 3));
}

TEST(CircleCircle, ApartBeyondSlackGivesNone) {
  const Circle c1{V(0, 0), 1.0}, c2{V(3, 0), 1.0};  // 1.0 apart
  EXPECT_EQ(intersect(c1, c2).count, 0);
  EXPECT_EQ(intersect(c1, c2, 0.5).count, 0);
  // Nested, 1.5 apart: beyond a slack of 1.0.
  EXPECT_EQ(intersect(Circle{V(0, 0), 3.0}, Circle{V(0.5, 0), 1.0}, 1.0).count, 0);
}

TEST(CircleCircle, ApartWithinSlackGivesMidpointOfClosestPoints) {
  // Apart: closest points (1, 0) on c1 and (2, 0) on c2.
  const Intersections r = intersect(Circle{V(0, 0), 1.0}, Circle{V(3, 0), 1.0}, 1.1);
  ASSERT_EQ(r.count, 1);
  expect_near(r.p[0], V(1.5, 0));
  // Same along a diagonal, unequal radii: closest points at 1 and 2.5 from c1 along u.
  const V u = V(1, 1).normalized();
  const Intersections d = intersect(Circle{V(1, 1), 1.0}, Circle{V(1, 1) + 4.0 * u, 1.5}, 1.6);
  ASSERT_EQ(d.count, 1);
  expect_near(d.p[0], V(1, 1) + 1.75 * u);
}

TEST(CircleCircle, NestedWithinSlackGivesMidpointOfClosestPoints) {
  // c2 inside c1: closest points (3, 0) on c1 and (1.5, 0) on c2.
  const Intersections r = intersect(Circle{V(0, 0), 3.0}, Circle{V(0.5, 0), 1.0}, 1.6);
  ASSERT_EQ(r.count, 1);
  expect_near(r.p[0], V(2.25, 0));
  // c1 inside c2: the gap is on the far side from c2's centre: (-1, 0) and (-2.5, 0).
  const Intersections s = intersect(Circle{V(0, 0), 1.0}, Circle{V(0.5, 0), 3.0}, 1.6);
  ASSERT_EQ(s.count, 1);
  expect_near(s.p[0], V(-1.75, 0));
}

TEST(CircleCircle, ConcentricGivesNone) {
  EXPECT_EQ(intersect(Circle{V(1, 2), 1.0}, Circle{V(1, 2), 2.0}).count, 0);
  EXPECT_EQ(intersect(Circle{V(1, 2), 1.0}, Circle{V(1, 2), 1.0}, 1.0).count, 0);
  EXPECT_EQ(intersect(Circle{V(1, 2), 1.0}, Circle{V(1, 2), 1.05}, 1.0).count, 0);
}

}  // namespace
}  // namespace echoloc
