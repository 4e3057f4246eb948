// Sectors between the walls meeting at a point (geometry/junction.h).
#include "geometry/junction.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;

double angle_of(const V& v) { return std::atan2(v.y(), v.x()); }

void expect_dir(const V& d, double angle) {
  EXPECT_NEAR(d.x(), std::cos(angle), 1e-9);
  EXPECT_NEAR(d.y(), std::sin(angle), 1e-9);
}

// The sector starting at `from_angle`; fails the test if there is none.
const JunctionSector* sector_from(const std::vector<JunctionSector>& s, double from_angle) {
  for (const JunctionSector& j : s)
    if (std::abs(std::remainder(angle_of(j.sector.from) - from_angle, 2 * kPi)) < 1e-9) return &j;
  ADD_FAILURE() << "no sector from " << from_angle;
  return nullptr;
}

double total_span(const std::vector<JunctionSector>& s) {
  double t = 0;
  for (const JunctionSector& j : s) t += j.span;
  return t;
}

// The corner of a room traversed counter-clockwise: walls (0,4)->(0,0) and (0,0)->(4,0), free
// on their left, i.e. inside the first quadrant.
TEST(Junction, RoomCornerHasOneFree90DegreeSector) {
  const std::vector<Target> walls{Target::plane(V(0, 4), V(0, 0), FreeSide::Left),
                                  Target::plane(V(0, 0), V(4, 0), FreeSide::Left)};
  const auto s = junction_sectors(V(0, 0), walls);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(total_span(s), 2 * kPi, 1e-9);
  const JunctionSector* in = sector_from(s, 0.0);
  const JunctionSector* out = sector_from(s, 0.5 * kPi);
  ASSERT_TRUE(in && out);
  EXPECT_NEAR(in->span, 0.5 * kPi, 1e-9);
  EXPECT_TRUE(in->free);
  expect_dir(in->sector.to, 0.5 * kPi);
  EXPECT_NEAR(out->span, 1.5 * kPi, 1e-9);
  EXPECT_FALSE(out->free);
  expect_dir(out->sector.to, 0.0);
  EXPECT_EQ(junction_degree(V(0, 0), walls), 2);
}

// The same walls with their free sides flipped (an obstacle's vertex): the 270-degree sector
// is the free one.
TEST(Junction, ObstacleVertexHasOneFree270DegreeSector) {
  const std::vector<Target> walls{Target::plane(V(0, 4), V(0, 0), FreeSide::Right),
                                  Target::plane(V(0, 0), V(4, 0), FreeSide::Right)};
  const auto s = junction_sectors(V(0, 0), walls);
  ASSERT_EQ(s.size(), 2u);
  const JunctionSector* in = sector_from(s, 0.0);
  const JunctionSector* out = sector_from(s, 0.5 * kPi);
  ASSERT_TRUE(in && out);
  EXPECT_FALSE(in->free);
  EXPECT_TRUE(out->free);
  EXPECT_NEAR(out->span, 1.5 * kPi, 1e-9);
}

TEST(Junction, MismatchedFreeSidesGiveNoFreeSector) {
  // One wall free inside the quadrant, the other free outside: no sector is free on both walls.
  const std::vector<Target> walls{Target::plane(V(0, 4), V(0, 0), FreeSide::Left),
                                  Target::plane(V(0, 0), V(4, 0), FreeSide::Right)};
  for (const JunctionSector& j : junction_sectors(V(0, 0), walls)) EXPECT_FALSE(j.free);
}

TEST(Junction, TwoSidedWallsMakeEverySectorFree) {
  const std::vector<Target> walls{Target::plane(V(0, 0), V(3, 3)), Target::plane(V(0, 0), V(-3, 0))};
  const auto s = junction_sectors(V(0, 0), walls);
  ASSERT_EQ(s.size(), 2u);
  for (const JunctionSector& j : s) EXPECT_TRUE(j.free);
  const JunctionSector* a = sector_from(s, 0.25 * kPi);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->span, 0.75 * kPi, 1e-9);
}

// A T: a wall along the x axis through the origin (free above) and a two-sided stem going up.
TEST(Junction, TJunctionHasThreeSectors) {
  const std::vector<Target> walls{Target::plane(V(-2, 0), V(2, 0), FreeSide::Left),
                                  Target::plane(V(0, 0), V(0, 2), FreeSide::Both)};
  EXPECT_EQ(junction_degree(V(0, 0), walls), 3);
  const auto s = junction_sectors(V(0, 0), walls);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(total_span(s), 2 * kPi, 1e-9);
  const JunctionSector* right = sector_from(s, 0.0);       // 0 -> 90
  const JunctionSector* left = sector_from(s, 0.5 * kPi);  // 90 -> 180
  const JunctionSector* below = sector_from(s, kPi);       // 180 -> 360
  ASSERT_TRUE(right && left && below);
  EXPECT_NEAR(right->span, 0.5 * kPi, 1e-9);
  EXPECT_NEAR(left->span, 0.5 * kPi, 1e-9);
  EXPECT_NEAR(below->span, kPi, 1e-9);
  EXPECT_TRUE(right->free);
  EXPECT_TRUE(left->free);
  EXPECT_FALSE(below->free);  // behind the one-sided wall
}

TEST(Junction, WallEndHasDegreeOneAndNoSectors) {
  const std::vector<Target> walls{Target::plane(V(0, 0), V(2, 0))};
  EXPECT_EQ(junction_degree(V(0, 0), walls), 1);
  EXPECT_EQ(junction_degree(V(2, 0), walls), 1);
  EXPECT_TRUE(junction_sectors(V(0, 0), walls).empty());
  // Within the 1 cm tolerance of the end.
  EXPECT_EQ(junction_degree(V(-0.005, 0.005), walls), 1);
  // A point in the middle of the wall: the wall leaves it both ways.
  EXPECT_EQ(junction_degree(V(1, 0), walls), 2);
  EXPECT_EQ(junction_sectors(V(1, 0), walls).size(), 2u);
  // Away from the wall.
  EXPECT_EQ(junction_degree(V(1, 0.5), walls), 0);
  EXPECT_EQ(junction_degree(V(2.5, 0), walls), 0);
}

TEST(Junction, NonPlaneTargetsAreIgnored) {
  const std::vector<Target> targets{Target::plane(V(0, 0), V(2, 0)), Target::cylinder(V(0, 0), 0.5),
                                    Target::corner(V(0, 0)), Target::edge(V(0, 0))};
  EXPECT_EQ(junction_degree(V(0, 0), targets), 1);
  EXPECT_TRUE(junction_sectors(V(0, 0), targets).empty());
}

TEST(Junction, WallsMeetingWithinToleranceJoin) {
  // The second wall starts 5 mm from the first's end.
  const std::vector<Target> walls{Target::plane(V(0, 4), V(0, 0), FreeSide::Left),
                                  Target::plane(V(0.005, 0), V(4, 0), FreeSide::Left)};
  const auto s = junction_sectors(V(0, 0), walls);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(std::count_if(s.begin(), s.end(), [](const JunctionSector& j) { return j.free; }), 1);
}

}  // namespace
}  // namespace echoloc
