// The sonar measurement model of thesis section 3.1 (geometry/sonar_model.h), poses, and the
// full prediction of Scene (cone Eq. 3.2, range limits, wedges, occlusion, box queries).
#include "geometry/sonar_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "geometry/pose2.h"
#include "geometry/predicates.h"
#include "geometry/scene.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Walls along a closed polygon, free space on the left of each edge.
std::vector<Target> polygon(const std::vector<V>& v) {
  std::vector<Target> walls;
  for (std::size_t k = 0; k < v.size(); ++k)
    walls.push_back(Target::plane(v[k], v[(k + 1) % v.size()], FreeSide::Left));
  return walls;
}

// `count` walls at random places in [0, extent)^2, random directions and lengths in [lo, hi).
std::vector<Target> random_walls(std::mt19937_64& rng, int count, double extent, double lo, double hi) {
  std::uniform_real_distribution<double> coord(0, extent), len(lo, hi), ang(-kPi, kPi);
  std::vector<Target> walls;
  for (int k = 0; k < count; ++k) {
    const V a(coord(rng), coord(rng));
    const double t = ang(rng);
    walls.push_back(Target::plane(a, a + len(rng) * V(std::cos(t), std::sin(t))));
  }
  return walls;
}

// A sensor at p looking straight at the reflection point of target t.
Pose2 looking_at(const V& p, const Target& t) {
  const Prediction g = target_geometry(p, t);
  return {p.x(), p.y(), g.theta_t};
}

// ---------------------------------------------------------------- Pose2

TEST(Pose2, WrapAngleRange) {
  EXPECT_NEAR(wrap_angle(0.1 + 2 * kPi), 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(0.1 - 4 * kPi), 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);  // (-pi, pi]
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_NEAR(wrap_angle(-kPi + 0.01), -kPi + 0.01, 1e-12);
  EXPECT_NEAR(wrap_angle(1.5 * kPi), -0.5 * kPi, 1e-12);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> a(-50, 50);
  for (int k = 0; k < 1000; ++k) {
    const double x = a(rng), w = wrap_angle(x);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(x), 1e-9);
    EXPECT_NEAR(std::sin(w), std::sin(x), 1e-9);
  }
}

TEST(Pose2, TransformAndInverseTransformRoundTrip) {
  const Pose2 p{1.0, -2.0, 0.7};
  const V local(0.3, 0.4);
  const V world = p.transform(local);
  EXPECT_NEAR(world.x(), 1.0 + std::cos(0.7) * 0.3 - std::sin(0.7) * 0.4, 1e-12);
  EXPECT_NEAR(world.y(), -2.0 + std::sin(0.7) * 0.3 + std::cos(0.7) * 0.4, 1e-12);
  const V back = p.inverse_transform(world);
  EXPECT_NEAR(back.x(), local.x(), 1e-12);
  EXPECT_NEAR(back.y(), local.y(), 1e-12);
}

TEST(Pose2, ComposeInverseRoundTrips) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> c(-5, 5), a(-kPi, kPi);
  for (int k = 0; k < 200; ++k) {
    const Pose2 p{c(rng), c(rng), a(rng)}, q{c(rng), c(rng), a(rng)};
    const V x(c(rng), c(rng));
    // (p * q) x = p (q x)
    const V lhs = p.compose(q).transform(x), rhs = p.transform(q.transform(x));
    EXPECT_NEAR((lhs - rhs).norm(), 0.0, 1e-9);
    // p * p^-1 = identity and p^-1 * p = identity
    for (const Pose2& id : {p.compose(p.inverse()), p.inverse().compose(p)}) {
      EXPECT_NEAR(id.x, 0.0, 1e-9);
      EXPECT_NEAR(id.y, 0.0, 1e-9);
      EXPECT_NEAR(wrap_angle(id.theta), 0.0, 1e-9);
    }
    // p^-1 x = inverse_transform(x)
    EXPECT_NEAR((p.inverse().transform(x) - p.inverse_transform(x)).norm(), 0.0, 1e-9);
    // (p * q)^-1 = q^-1 * p^-1
    const Pose2 a1 = p.compose(q).inverse(), a2 = q.inverse().compose(p.inverse());
    EXPECT_NEAR(a1.x, a2.x, 1e-9);
    EXPECT_NEAR(a1.y, a2.y, 1e-9);
    EXPECT_NEAR(wrap_angle(a1.theta - a2.theta), 0.0, 1e-9);
    EXPECT_LE(std::abs(p.compose(q).theta), kPi);
  }
}

TEST(Pose2, CircularMean) {
  const double a[] = {kPi - 0.1, -kPi + 0.1};
  EXPECT_NEAR(std::abs(circular_mean(a)), kPi, 1e-9);
  const double b[] = {0.2, 0.4};
  EXPECT_NEAR(circular_mean(b), 0.3, 1e-9);
}

// ---------------------------------------------------------------- plane geometry

TEST(TargetGeometry, PlaneReturnIsThePerpendicularRange) {
  const Target wall = Target::plane(V(0, 0), V(10, 0), FreeSide::Left);  // free side y > 0
  const Prediction p = target_geometry(V(3, 2), wall);
  ASSERT_EQ(p.visibility, Visibility::Visible);
  EXPECT_NEAR(p.range, 2.0, 1e-12);
  EXPECT_NEAR(p.point.x(), 3.0, 1e-12);
  EXPECT_NEAR(p.point.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.theta_t, -0.5 * kPi, 1e-12);  // the perpendicular's bearing

  // A slanted wall: the range is the perpendicular distance, theta_t the bearing of -n.
  const Target slant = Target::plane(V(0, 0), V(4, 4));  // y = x
  const Prediction q = target_geometry(V(0, 2), slant);
  ASSERT_TRUE(q.visible());
  EXPECT_NEAR(q.range, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(q.theta_t, -0.25 * kPi, 1e-12);
  EXPECT_NEAR(q.point.x(), 1.0, 1e-12);
  EXPECT_NEAR(q.point.y(), 1.0, 1e-12);
}

TEST(TargetGeometry, OffSegmentWhenTheFootMissesTheSegment) {
  const Target wall = Target::plane(V(0, 0), V(10, 0));
  EXPECT_EQ(target_geometry(V(12, 2), wall).visibility, Visibility::OffSegment);
  EXPECT_EQ(target_geometry(V(-0.1, 2), wall).visibility, Visibility::OffSegment);
  EXPECT_EQ(target_geometry(V(9.9, 2), wall).visibility, Visibility::Visible);
}

TEST(TargetGeometry, OneSidedPlaneIsWrongSideFromBehind) {
  const Target left = Target::plane(V(0, 0), V(10, 0), FreeSide::Left);
  const Target right = Target::plane(V(0, 0), V(10, 0), FreeSide::Right);
  const Target both = Target::plane(V(0, 0), V(10, 0), FreeSide::Both);
  EXPECT_EQ(target_geometry(V(3, -2), left).visibility, Visibility::WrongSide);
  EXPECT_EQ(target_geometry(V(3, 2), right).visibility, Visibility::WrongSide);
  EXPECT_EQ(target_geometry(V(3, -2), right).visibility, Visibility::Visible);
  EXPECT_EQ(target_geometry(V(3, -2), both).visibility, Visibility::Visible);
  EXPECT_EQ(target_geometry(V(3, 2), both).visibility, Visibility::Visible);
  EXPECT_EQ(target_geometry(V(3, 0), both).visibility, Visibility::WrongSide);  // on the line
}

// ---------------------------------------------------------------- Eq. 3.2 and range limits

TEST(Cone, InConeJustInsideAndOutsideHalfBeta) {
  const double beta = 50 * kDeg, t = 0.3;
  EXPECT_TRUE(in_cone(t, t, beta));
  EXPECT_TRUE(in_cone(t + 0.5 * beta - 1e-6, t, beta));
  EXPECT_TRUE(in_cone(t - 0.5 * beta + 1e-6, t, beta));
  EXPECT_FALSE(in_cone(t + 0.5 * beta + 1e-6, t, beta));
  EXPECT_FALSE(in_cone(t - 0.5 * beta - 1e-6, t, beta));
  // Across the +-pi seam.
  EXPECT_TRUE(in_cone(kPi - 0.1, -kPi + 0.1, beta));
  EXPECT_FALSE(in_cone(kPi - 0.5, -kPi + 0.5, beta));
}

TEST(Cone, ScenePredictGivesOutOfConeBeyondHalfBeta) {
  const Scene scene({Target::plane(V(0, 0), V(10, 0), FreeSide::Left)});
  SonarModel model;
  model.beta = 40 * kDeg;
  const double t = -0.5 * kPi;  // bearing of the wall from (5, 2)
  for (double off : {0.0, 19.9 * kDeg, -19.9 * kDeg}) {
    const Prediction p = scene.predict({5, 2, t + off}, 0, model);
    EXPECT_EQ(p.visibility, Visibility::Visible) << off;
    EXPECT_NEAR(p.range, 2.0, 1e-12);
  }
  for (double off : {20.1 * kDeg, -20.1 * kDeg, 90 * kDeg, kPi})
    EXPECT_EQ(scene.predict({5, 2, t + off}, 0, model).visibility, Visibility::OutOfCone) << off;
}

TEST(RangeLimits, BelowMinOrAboveMaxIsOutOfRange) {
  const Scene scene({Target::plane(V(0, 0), V(10, 0), FreeSide::Left)});
  SonarModel model;
  model.min_range = 0.5;
  model.max_range = 3.0;
  EXPECT_EQ(scene.predict({5, 0.3, -0.5 * kPi}, 0, model).visibility, Visibility::OutOfRange);
  EXPECT_EQ(scene.predict({5, 4.0, -0.5 * kPi}, 0, model).visibility, Visibility::OutOfRange);
  EXPECT_EQ(scene.predict({5, 2.0, -0.5 * kPi}, 0, model).visibility, Visibility::Visible);
  EXPECT_EQ(scene.predict({5, 2.99, -0.5 * kPi}, 0, model).visibility, Visibility::Visible);
  EXPECT_EQ(scene.predict({5, 0.51, -0.5 * kPi}, 0, model).visibility, Visibility::Visible);
}

// ---------------------------------------------------------------- occlusion

TEST(Occlusion, WallHiddenBehindAPillar) {
  const Scene scene({Target::plane(V(0, 0), V(10, 0), FreeSide::Left), Target::cylinder(V(3, 1), 0.3)});
  const SonarModel model;
  // Straight down from (3, 2): the pillar is in the way.
  const Prediction hidden = scene.predict({3, 2, -0.5 * kPi}, 0, model);
  EXPECT_EQ(hidden.visibility, Visibility::Occluded);
  EXPECT_NEAR(hidden.range, 2.0, 1e-12);  // geometry still reported
  // The pillar itself is heard, at centre distance - radius.
  const Prediction pillar = scene.predict({3, 2, -0.5 * kPi}, 1, model);
  EXPECT_EQ(pillar.visibility, Visibility::Visible);
  EXPECT_NEAR(pillar.range, 0.7, 1e-12);
  // Moved sideways past the pillar: the wall is heard.
  EXPECT_EQ(scene.predict({5, 2, -0.5 * kPi}, 0, model).visibility, Visibility::Visible);
  EXPECT_EQ(scene.predict({3.4, 2, -0.5 * kPi}, 0, model).visibility, Visibility::Visible);
  EXPECT_TRUE(scene.occluded(V(3, 2), V(3, 0), 0));
  EXPECT_FALSE(scene.occluded(V(3.4, 2), V(3.4, 0), 0));
}

TEST(Occlusion, WallHiddenBehindAnotherWall) {
  const Scene scene({Target::plane(V(0, 0), V(10, 0), FreeSide::Left), Target::plane(V(2, 1), V(4, 1))});
  const SonarModel model;
  EXPECT_EQ(scene.predict({3, 2, -0.5 * kPi}, 0, model).visibility, Visibility::Occluded);
  const Prediction front = scene.predict({3, 2, -0.5 * kPi}, 1, model);
  EXPECT_EQ(front.visibility, Visibility::Visible);
  EXPECT_NEAR(front.range, 1.0, 1e-12);
  EXPECT_EQ(scene.predict({6, 2, -0.5 * kPi}, 0, model).visibility, Visibility::Visible);
}

TEST(Occlusion, IgnoredTargetAndLastCentimetreDoNotOcclude) {
  const Scene scene({Target::plane(V(0, 0), V(10, 0)), Target::cylinder(V(5, 5), 1.0)});
  // The wall is the target of its own echo.
  EXPECT_FALSE(scene.occluded(V(3, 2), V(3, 0), 0));
  // A ray through the wall is occluded by it when it is not the ignored one.
  EXPECT_TRUE(scene.occluded(V(3, 2), V(3, -1), 1));
  // The cylinder blocks a ray through it, but not one ending on its surface (the last
  // centimetre is not tested), even when it is not the ignored target.
  EXPECT_TRUE(scene.occluded(V(5, 8), V(5, 2), 0));
  EXPECT_FALSE(scene.occluded(V(5, 8), V(5, 6), 1));
  EXPECT_FALSE(scene.occluded(V(5, 8), V(5, 6), 0));
}

// Scene::occluded walks the grid cells along the path only, and decides most of a corner's or
// edge's own echoes by the point's view: it must agree exactly with the exact predicates
// applied to every target, for paths in any direction (axis-aligned, within a hair of
// vertical, from outside the map, ending on a wall; from a point along a wall through it).
TEST(Occlusion, CellWalkAgreesWithEveryTargetTested) {
  std::mt19937_64 rng(515);
  std::uniform_real_distribution<double> coord(0, 40), len(0.2, 8), ang(-kPi, kPi), unit(0, 1);
  std::vector<Target> targets = random_walls(rng, 150, 40, 0.2, 8);
  for (int k = 0; k < 15; ++k) targets.push_back(Target::cylinder(V(coord(rng), coord(rng)), 0.1 + 0.5 * unit(rng)));
  for (int k = 0; k < 15; ++k) targets.push_back(Target::corner(V(coord(rng), coord(rng))));
  // Points where walls meet or pass: at a wall's end, inside one, and just off one.
  for (int k = 0; k < 15; ++k) {
    const Target& w = targets[k];
    targets.push_back(Target::corner(w.a));
    targets.push_back(Target::edge(w.a + 0.5 * (w.b - w.a)));
    targets.push_back(Target::edge(w.a + 0.3 * (w.b - w.a) + 1e-7 * V(-(w.b - w.a).y(), (w.b - w.a).x())));
  }
  const Scene scene(targets);
  const auto brute = [&](const V& from, const V& to, int ignore) {
    const V d = to - from;
    if (d.norm() <= 0.01) return false;
    const V end = to - (0.01 / d.norm()) * d;
    for (int k = 0; k < static_cast<int>(targets.size()); ++k) {
      const Target& t = targets[k];
      if (k == ignore || !t.occludes()) continue;
      if (t.type == TargetType::Plane ? detail::segments_intersect(from, end, t.a, t.b)
                                      : detail::segment_within(from, end, t.a, t.radius))
        return true;
    }
    return false;
  };
  int blocked = 0, paths = 0;
  for (int q = 0; q < 4000; ++q, ++paths) {
    V from(coord(rng) * 1.2 - 4, coord(rng) * 1.2 - 4);
    const double t = q % 4 == 0 ? kPi / 2 * (q % 16 / 4) : ang(rng);  // every 4th axis-aligned
    V to = from + len(rng) * 1.5 * V(std::cos(t), std::sin(t));
    if (q % 7 == 1) to = V(from.x() + 1e-9 * (unit(rng) - 0.5), to.y());  // a hair off vertical
    if (q % 11 == 2) {                                                    // ending on a wall
      const Target& w = targets[q % 150];
      to = w.a + unit(rng) * (w.b - w.a);
    }
    const int ignore = q % 3 == 0 ? q % static_cast<int>(targets.size()) : -1;
    const bool expected = brute(from, to, ignore);
    blocked += expected;
    ASSERT_EQ(scene.occluded(from, to, ignore), expected)
        << "path " << q << " from " << from.transpose() << " to " << to.transpose();
  }
  EXPECT_GT(blocked, paths / 5);  // both outcomes well represented
  EXPECT_LT(blocked, paths * 4 / 5);
  // A point target's own echo (the view that decides most of them without a walk): from
  // anywhere, and along the walls that meet at it.
  std::vector<int> points;
  for (int k = 0; k < static_cast<int>(targets.size()); ++k)
    if (targets[k].is_point()) points.push_back(k);
  int point_blocked = 0, point_paths = 0;
  for (int q = 0; q < 20000; ++q, ++point_paths) {
    const int k = points[q % points.size()];
    const V p = targets[k].a;
    V from = p + len(rng) * 2.5 * V(std::cos(ang(rng)), std::sin(ang(rng)));
    if (q % 9 == 0) {  // along a wall through or near the point
      const Target& w = targets[q % 15];
      from = p + unit(rng) * 20.0 * (w.b - w.a).normalized() * (q % 2 ? 1.0 : -1.0);
    }
    const bool expected = brute(from, p, k);
    point_blocked += expected;
    ASSERT_EQ(scene.occluded(from, p, k), expected)
        << "point " << k << " at " << p.transpose() << " from " << from.transpose();
  }
  EXPECT_GT(point_blocked, point_paths / 5);
  EXPECT_LT(point_blocked, point_paths * 4 / 5);
}

// ---------------------------------------------------------------- corners and edges

TEST(Wedge, CornerOfASquareRoomIsSeenFromInsideOnly) {
  std::vector<Target> targets = polygon({V(0, 0), V(4, 0), V(4, 4), V(0, 4)});  // CCW room
  const Target given = Target::corner(V(0, 0));
  ASSERT_TRUE(given.wedge.empty());
  targets.push_back(given);
  for (V p : {V(4, 0), V(4, 4), V(0, 4)}) targets.push_back(Target::corner(p));
  const Scene scene(targets);
  const int corner = 4;
  // Scene derived a single 90-degree wedge facing into the room.
  ASSERT_EQ(scene.targets()[corner].wedge.size(), 1u);
  const Sector& w = scene.targets()[corner].wedge[0];
  EXPECT_NEAR(std::abs(w.from.x() * w.to.y() - w.from.y() * w.to.x()), 1.0, 1e-9);  // 90 degrees

  const SonarModel model;
  const Prediction inside = scene.predict(looking_at(V(1, 1), scene.targets()[corner]), corner, model);
  EXPECT_EQ(inside.visibility, Visibility::Visible);
  EXPECT_NEAR(inside.range, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(inside.theta_t, -0.75 * kPi, 1e-12);
  EXPECT_EQ(scene.predict(looking_at(V(3, 0.5), scene.targets()[corner]), corner, model).visibility,
            Visibility::Visible);
  // Outside the room, behind the corner.
  const Prediction outside = scene.predict(looking_at(V(-1, -1), scene.targets()[corner]), corner, model);
  EXPECT_EQ(outside.visibility, Visibility::WrongSide);
  EXPECT_EQ(target_geometry(V(-1, 2), scene.targets()[corner]).visibility, Visibility::WrongSide);
  EXPECT_EQ(target_geometry(V(2, -1), scene.targets()[corner]).visibility, Visibility::WrongSide);
  // Every corner is seen from the room's centre.
  for (int k = 4; k < 8; ++k)
    EXPECT_EQ(scene.predict(looking_at(V(2, 2), scene.targets()[k]), k, model).visibility, Visibility::Visible) << k;
  // Without walls the same corner has no wedge: seen from everywhere.
  const Scene lone({Target::corner(V(0, 0))});
  EXPECT_TRUE(lone.targets()[0].wedge.empty());
  EXPECT_EQ(lone.predict(looking_at(V(-1, -1), lone.targets()[0]), 0, model).visibility, Visibility::Visible);
}

TEST(Wedge, EdgeOfABoxObstacleIsSeenFromOutsideOnly) {
  // Clockwise box: free space outside.
  std::vector<Target> targets = polygon({V(5, 5), V(5, 6), V(6, 6), V(6, 5)});
  targets.push_back(Target::edge(V(5, 5)));
  const Scene scene(targets);
  const int edge = 4;
  ASSERT_EQ(scene.targets()[edge].wedge.size(), 1u);
  const SonarModel model;
  const Prediction out = scene.predict(looking_at(V(4, 4), scene.targets()[edge]), edge, model);
  EXPECT_EQ(out.visibility, Visibility::Visible);
  EXPECT_NEAR(out.range, std::sqrt(2.0), 1e-12);
  // The 270-degree free side includes directions along the walls' outside.
  EXPECT_EQ(scene.predict(looking_at(V(4, 5.5), scene.targets()[edge]), edge, model).visibility, Visibility::Visible);
  EXPECT_EQ(scene.predict(looking_at(V(5.5, 4), scene.targets()[edge]), edge, model).visibility, Visibility::Visible);
  // From inside the box.
  EXPECT_EQ(target_geometry(V(5.5, 5.5), scene.targets()[edge]).visibility, Visibility::WrongSide);
  EXPECT_EQ(target_geometry(V(5.2, 5.7), scene.targets()[edge]).visibility, Visibility::WrongSide);
}

// ---------------------------------------------------------------- cylinders

TEST(TargetGeometry, CylinderRangeIsCentreDistanceMinusRadius) {
  const Target c = Target::cylinder(V(5, 5), 0.5);
  const Prediction p = target_geometry(V(8, 5), c);
  ASSERT_TRUE(p.visible());
  EXPECT_NEAR(p.range, 2.5, 1e-12);
  EXPECT_NEAR(std::abs(p.theta_t), kPi, 1e-12);
  EXPECT_NEAR(p.point.x(), 5.5, 1e-12);
  EXPECT_NEAR(p.point.y(), 5.0, 1e-12);
  const Prediction d = target_geometry(V(7, 7), c);
  EXPECT_NEAR(d.range, std::sqrt(8.0) - 0.5, 1e-12);
  EXPECT_NEAR(d.theta_t, -0.75 * kPi, 1e-12);
  EXPECT_EQ(target_geometry(V(5.2, 5.1), c).visibility, Visibility::InsideTarget);
  EXPECT_EQ(target_geometry(V(5, 5), c).visibility, Visibility::InsideTarget);
}

// ---------------------------------------------------------------- box queries

double cross(const V& u, const V& v) { return u.x() * v.y() - u.y() * v.x(); }

// Closed segments ab and cd share a point (plain floating point; the random data is generic).
bool segments_meet(const V& a, const V& b, const V& c, const V& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return d1 * d2 <= 0 && d3 * d4 <= 0;
}

// Brute force, by a different method from the library's clipping: an end inside the box, or a
// crossing of one of its four sides.
bool segment_touches(const V& a, const V& b, const Eigen::AlignedBox2d& box) {
  if (box.contains(a) || box.contains(b)) return true;
  const V c[4] = {box.corner(Eigen::AlignedBox2d::BottomLeft), box.corner(Eigen::AlignedBox2d::BottomRight),
                  box.corner(Eigen::AlignedBox2d::TopRight), box.corner(Eigen::AlignedBox2d::TopLeft)};
  for (int k = 0; k < 4; ++k)
    if (segments_meet(a, b, c[k], c[(k + 1) % 4])) return true;
  return false;
}

bool touches(const Target& t, const Eigen::AlignedBox2d& box) {
  switch (t.type) {
    case TargetType::Plane:
      return segment_touches(t.a, t.b, box);
    case TargetType::Cylinder:
      return box.squaredExteriorDistance(t.a) <= t.radius * t.radius;
    default:
      return box.contains(t.a);
  }
}

TEST(SceneQuery, SupersetOfTargetsTouchingABox) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> coord(0, 60), size(0.05, 8);
  std::vector<Target> targets = random_walls(rng, 200, 60, 0.2, 6);
  for (int k = 0; k < 10; ++k) targets.push_back(Target::cylinder(V(coord(rng), coord(rng)), 0.3));
  for (int k = 0; k < 10; ++k) targets.push_back(Target::corner(V(coord(rng), coord(rng))));
  const Scene scene(targets);
  std::size_t total_found = 0, total_true = 0;
  for (int q = 0; q < 300; ++q) {
    const V lo(coord(rng) - 5, coord(rng) - 5);
    const Eigen::AlignedBox2d box(lo, lo + V(size(rng), size(rng)));
    std::vector<int> out{-7};  // query appends
    scene.query(box, out);
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out[0], -7);
    const std::vector<int> found(out.begin() + 1, out.end());
    EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
    EXPECT_EQ(std::adjacent_find(found.begin(), found.end()), found.end());
    for (int k = 0; k < static_cast<int>(targets.size()); ++k) {
      if (!touches(targets[k], box)) continue;
      ++total_true;
      EXPECT_TRUE(std::binary_search(found.begin(), found.end(), k)) << "query " << q << " missed target " << k;
    }
    total_found += found.size();
  }
  EXPECT_GT(total_true, 100u);                        // the boxes did hit targets
  EXPECT_LT(total_found, 300u * targets.size() / 4);  // and the index did prune
  // A box entirely outside the map.
  std::vector<int> none;
  scene.query(Eigen::AlignedBox2d(V(500, 500), V(501, 501)), none);
  EXPECT_TRUE(none.empty());
}

// The ring query: a subset of the box query holding every target with a point in the box at a
// distance from the centre within [r0, r1] (sampled along each target).
TEST(SceneQuery, RingKeepsTargetsAtItsDistances) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> coord(0, 60), radius(0, 12), width(0, 0.5);
  std::vector<Target> targets = random_walls(rng, 200, 60, 0.2, 6);
  for (int k = 0; k < 20; ++k) targets.push_back(Target::corner(V(coord(rng), coord(rng))));
  const Scene scene(targets);
  std::size_t in_box = 0, in_ring = 0, hits = 0;
  for (int q = 0; q < 300; ++q) {
    const V c(coord(rng), coord(rng));
    const double r0 = radius(rng), r1 = r0 + width(rng);
    const Eigen::AlignedBox2d box(c - V::Constant(r1), c + V::Constant(r1));
    std::vector<int> all, ring;
    scene.query(box, all);
    scene.query(box, c, r0, r1, ring);
    EXPECT_TRUE(std::includes(all.begin(), all.end(), ring.begin(), ring.end())) << q;
    for (int k = 0; k < static_cast<int>(targets.size()); ++k) {
      const Target& t = targets[k];
      bool touches_ring = false;
      for (int s = 0; s <= 200 && !touches_ring; ++s) {
        const V x = t.type == TargetType::Plane ? V(t.a + (t.b - t.a) * (s / 200.0)) : t.a;
        const double d = (x - c).norm();
        touches_ring = box.contains(x) && d >= r0 && d <= r1;
      }
      if (!touches_ring) continue;
      ++hits;
      EXPECT_TRUE(std::binary_search(ring.begin(), ring.end(), k)) << "query " << q << " missed target " << k;
    }
    in_box += all.size();
    in_ring += ring.size();
  }
  EXPECT_GT(hits, 50u);                // the rings did cross targets
  EXPECT_LT(in_ring, in_box * 3 / 4);  // and discarded cells the box alone keeps
}

}  // namespace
}  // namespace echoloc
