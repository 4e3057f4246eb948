// Corners and edges derived from walls (maps/derive.h).
#include "maps/derive.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

namespace echoloc {
namespace {

using V = Eigen::Vector2d;

std::vector<V> points_of(const FeatureMap& m, TargetType type) {
  std::vector<V> out;
  for (const Feature& f : m.features)
    if (f.target.type == type) out.push_back(f.target.a);
  return out;
}

int count_of(const FeatureMap& m, TargetType type) {
  return static_cast<int>(
      std::count_if(m.features.begin(), m.features.end(), [&](const Feature& f) { return f.target.type == type; }));
}

// Every expected point is present (within 1 mm) exactly once.
void expect_points(const std::vector<V>& got, const std::vector<V>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (const V& w : want)
    EXPECT_EQ(std::count_if(got.begin(), got.end(), [&](const V& g) { return (g - w).norm() < 1e-3; }), 1)
        << "(" << w.x() << ", " << w.y() << ")";
}

TEST(PolygonWalls, CounterClockwiseRoomIsFreeInside) {
  const auto walls = polygon_walls({V(0, 0), V(5, 0), V(5, 3), V(0, 3)});
  ASSERT_EQ(walls.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const Target& t = walls[k].target;
    EXPECT_EQ(t.type, TargetType::Plane);
    EXPECT_EQ(t.free_side, FreeSide::Left);
    EXPECT_EQ(t.b, walls[(k + 1) % 4].target.a);  // closed
    // The room centre is on the free (left) side of every wall.
    const V d = t.b - t.a, c = V(2.5, 1.5) - t.a;
    EXPECT_GT(d.x() * c.y() - d.y() * c.x(), 0.0);
  }
}

TEST(Derive, RectangleRoomGivesFourCornersNoEdges) {
  const std::vector<V> v{V(0, 0), V(5, 0), V(5, 3.5), V(0, 3.5)};
  const FeatureMap m = derive_corners_and_edges({"rect", polygon_walls(v)});
  EXPECT_EQ(count_of(m, TargetType::Plane), 4);
  EXPECT_EQ(count_of(m, TargetType::Edge), 0);
  expect_points(points_of(m, TargetType::Corner), v);
  EXPECT_EQ(m.name, "rect");
  // The walls come first, unchanged.
  for (int k = 0; k < 4; ++k) EXPECT_EQ(m.features[k].target.type, TargetType::Plane);
}

TEST(Derive, LShapedRoomGivesFiveCornersAndOneEdge) {
  const std::vector<V> v{V(0, 0), V(8, 0), V(8, 4), V(4, 4), V(4, 7), V(0, 7)};
  const FeatureMap m = derive_corners_and_edges({"l", polygon_walls(v)});
  expect_points(points_of(m, TargetType::Corner), {V(0, 0), V(8, 0), V(8, 4), V(4, 7), V(0, 7)});
  expect_points(points_of(m, TargetType::Edge), {V(4, 4)});  // the reflex vertex
}

TEST(Derive, ClockwiseBoxObstacleGivesFourEdges) {
  const std::vector<V> v{V(1, 1), V(1, 2), V(3, 2), V(3, 1)};  // clockwise: free outside
  const FeatureMap m = derive_corners_and_edges({"box", polygon_walls(v)});
  EXPECT_EQ(count_of(m, TargetType::Corner), 0);
  expect_points(points_of(m, TargetType::Edge), v);
}

TEST(Derive, RoomWithObstacle) {
  auto walls = polygon_walls({V(0, 0), V(10, 0), V(10, 10), V(0, 10)});
  const auto box = polygon_walls({V(4, 4), V(4, 5), V(5, 5), V(5, 4)});
  walls.insert(walls.end(), box.begin(), box.end());
  const FeatureMap m = derive_corners_and_edges({"room", walls});
  EXPECT_EQ(count_of(m, TargetType::Corner), 4);
  EXPECT_EQ(count_of(m, TargetType::Edge), 4);
}

TEST(Derive, FreeWallEndsAreEdges) {
  const FeatureMap m = derive_corners_and_edges({"wall", {{Target::plane(V(0, 0), V(3, 1)), {}}}});
  EXPECT_EQ(count_of(m, TargetType::Corner), 0);
  expect_points(points_of(m, TargetType::Edge), {V(0, 0), V(3, 1)});
}

TEST(Derive, TwoSidedWallsMeetingGiveCornerAndEdge) {
  const FeatureMap m = derive_corners_and_edges(
      {"thin", {{Target::plane(V(0, 0), V(2, 0)), {}}, {Target::plane(V(0, 0), V(0, 2)), {}}}});
  // At the junction: a 90-degree free sector (corner) and a 270-degree one (edge); the two
  // free ends are edges.
  expect_points(points_of(m, TargetType::Corner), {V(0, 0)});
  expect_points(points_of(m, TargetType::Edge), {V(0, 0), V(2, 0), V(0, 2)});
}

TEST(Derive, RunningTwiceAddsNothing) {
  const std::vector<V> v{V(0, 0), V(8, 0), V(8, 4), V(4, 4), V(4, 7), V(0, 7)};
  const FeatureMap once = derive_corners_and_edges({"l", polygon_walls(v)});
  const FeatureMap twice = derive_corners_and_edges(once);
  ASSERT_EQ(twice.features.size(), once.features.size());
  for (std::size_t k = 0; k < once.features.size(); ++k) {
    EXPECT_EQ(twice.features[k].target.type, once.features[k].target.type);
    EXPECT_EQ(twice.features[k].target.a, once.features[k].target.a);
  }
  EXPECT_EQ(once.features.size(), 6u + 5u + 1u);
}

TEST(Derive, ExistingPointsAreKeptNotDuplicated) {
  auto features = polygon_walls({V(0, 0), V(5, 0), V(5, 3), V(0, 3)});
  features.push_back({Target::corner(V(0.004, 0.003)), std::int64_t{42}});  // within 1 cm
  const FeatureMap m = derive_corners_and_edges({"rect", features});
  EXPECT_EQ(count_of(m, TargetType::Corner), 4);
  // The given corner keeps its id and position.
  EXPECT_EQ(m.features[4].target.a, V(0.004, 0.003));
  EXPECT_EQ(std::get<std::int64_t>(m.features[4].id), 42);
}

}  // namespace
}  // namespace echoloc
