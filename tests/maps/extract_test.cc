// Feature maps extracted from laser scans (maps/extract.h), on synthetic scans of a known room:
// a 12 m x 8 m room with a doorway and a pillar, a walking person, a noisy laser driven round
// the room. The walls, corners, doorway edges and the pillar come back within a few
// centimetres; the person leaves nothing.
#include "maps/extract.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "data/laser_points.h"
#include "geometry/distances.h"
#include "geometry/errors.h"
#include "support/laser.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;

struct Room {
  std::vector<Target> walls;  // the structure: the room with a doorway at x in [5, 5.9], y = 0
  Target pillar = Target::cylinder(V(8.0, 5.0), 0.3);
  std::vector<V> person;  // the walking person's centre at each scan
  std::vector<Pose2> poses;
};

Room make_room() {
  Room r;
  r.walls = {Target::plane(V(0, 0), V(5, 0)), Target::plane(V(5.9, 0), V(12, 0)), Target::plane(V(12, 0), V(12, 8)),
             Target::plane(V(12, 8), V(0, 8)), Target::plane(V(0, 8), V(0, 0))};
  for (int k = 0; k < 60; ++k) {  // twice round an ellipse, facing along it, looking slightly out
    const double a = 2.0 * std::numbers::pi * k / 30.0;
    r.poses.push_back({6.0 + 3.5 * std::cos(a), 4.0 + 2.2 * std::sin(a), a + std::numbers::pi / 2 - 0.4});
    r.person.push_back(V(2.0 + 0.13 * k, 2.5 + 0.04 * k));  // 0.14 m per scan, across the room
  }
  return r;
}

std::vector<ScanPoints> scans_of(const Room& room, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<ScanPoints> out;
  for (std::size_t k = 0; k < room.poses.size(); ++k) {
    std::vector<Target> world = room.walls;
    world.push_back(room.pillar);
    world.push_back(Target::cylinder(room.person[k], 0.15));
    const LaserScan scan = testing::laser_scan(world, room.poses[k], {.sigma = sigma}, &rng);
    out.push_back(laser_points(scan, scan.pose, 0.05, 20.0));
  }
  return out;
}

std::vector<const Target*> of_type(const FeatureMap& m, TargetType type) {
  std::vector<const Target*> out;
  for (const Feature& f : m.features)
    if (f.target.type == type) out.push_back(&f.target);
  return out;
}

class Extraction_ : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    room_ = new Room(make_room());
    result_ = new Extraction(extract_map(scans_of(*room_, 0.01, 3)));
  }
  static void TearDownTestSuite() {
    delete room_;
    delete result_;
  }
  static Room* room_;
  static Extraction* result_;
};
Room* Extraction_::room_ = nullptr;
Extraction* Extraction_::result_ = nullptr;

TEST_F(Extraction_, RecoversEveryWallWithinTolerance) {
  const auto planes = of_type(result_->map, TargetType::Plane);
  ASSERT_EQ(planes.size(), room_->walls.size());
  for (const Target& wall : room_->walls) {
    // Some extracted plane lies along the wall: both its ends within 3 cm of the true segment,
    // and it covers the wall to within 5 cm at each end.
    bool found = false;
    for (const Target* p : planes) {
      if (point_segment_distance(p->a, wall.a, wall.b) > 0.03 || point_segment_distance(p->b, wall.a, wall.b) > 0.03)
        continue;
      found = point_segment_distance(wall.a, p->a, p->b) < 0.05 && point_segment_distance(wall.b, p->a, p->b) < 0.05;
      if (found) break;
    }
    EXPECT_TRUE(found) << "wall (" << wall.a.transpose() << ") - (" << wall.b.transpose() << ")";
  }
}

TEST_F(Extraction_, WallsReflectTowardsTheRoom) {
  const V inside(6.0, 4.0);
  for (const Target* p : of_type(result_->map, TargetType::Plane)) {
    const V d = p->b - p->a, c = inside - p->a;
    const double side = d.x() * c.y() - d.y() * c.x();
    ASSERT_NE(p->free_side, FreeSide::Both);
    EXPECT_EQ(p->free_side, side > 0 ? FreeSide::Left : FreeSide::Right);
  }
}

TEST_F(Extraction_, CornersWhereWallsMeetAndEdgesAtTheDoorway) {
  const auto corners = of_type(result_->map, TargetType::Corner);
  const auto edges = of_type(result_->map, TargetType::Edge);
  for (const V& want : {V(0, 0), V(12, 0), V(12, 8), V(0, 8)}) {
    int n = 0;
    for (const Target* c : corners) n += (c->a - want).norm() < 0.03;
    EXPECT_EQ(n, 1) << "corner at " << want.transpose();
  }
  EXPECT_EQ(corners.size(), 4u);
  for (const V& want : {V(5, 0), V(5.9, 0)}) {
    int n = 0;
    for (const Target* e : edges) n += (e->a - want).norm() < 0.05;
    EXPECT_EQ(n, 1) << "doorway edge at " << want.transpose();
  }
  EXPECT_EQ(edges.size(), 2u);
}

TEST_F(Extraction_, FindsThePillarAsACylinder) {
  const auto cylinders = of_type(result_->map, TargetType::Cylinder);
  ASSERT_EQ(cylinders.size(), 1u);
  EXPECT_LT((cylinders[0]->a - room_->pillar.a).norm(), 0.03);
  EXPECT_NEAR(cylinders[0]->radius, room_->pillar.radius, 0.03);
}

TEST_F(Extraction_, DropsTheWalkingPerson) {
  for (const Feature& f : result_->map.features)
    for (const V& p : room_->person) {
      const double d = f.target.type == TargetType::Plane ? point_segment_distance(p, f.target.a, f.target.b)
                                                          : (f.target.a - p).norm();
      EXPECT_GT(d, 0.5) << to_string(f.target.type) << " near the person at " << p.transpose();
    }
  EXPECT_GT(result_->stats.circles, result_->stats.cylinders_kept);  // the person was seen, then dropped
}

TEST_F(Extraction_, ExplainsAlmostEveryPoint) {
  const ExtractStats& s = result_->stats;
  EXPECT_EQ(s.scans, 60u);
  EXPECT_GT(s.points, 5000u);
  // Everything but the person's points (a few per scan) lies within 5 cm of a feature.
  EXPECT_GT(s.explained_fraction(), 0.95);
  EXPECT_LE(s.explained, s.points);
}

TEST(Extract, ParallelWallsOfOneThickWallStaySeparate) {
  // A 0.2 m thick partition seen from both sides: two walls, each reflecting on its own side.
  const std::vector<Target> world{Target::plane(V(0, 0), V(10, 0)), Target::plane(V(0, 0.2), V(10, 0.2))};
  std::vector<ScanPoints> scans;
  for (int k = 0; k < 10; ++k) {
    for (const double y : {-2.0, 2.2}) {
      const Pose2 pose{1.0 + 0.8 * k, y, y < 0 ? std::numbers::pi / 2 : -std::numbers::pi / 2};
      const LaserScan scan = testing::laser_scan(world, pose);
      scans.push_back(laser_points(scan, scan.pose, 0.05, 20.0));
    }
  }
  const Extraction ex = extract_map(scans);
  const auto planes = of_type(ex.map, TargetType::Plane);
  ASSERT_EQ(planes.size(), 2u);
  for (const Target* p : planes) {
    const bool upper = p->a.y() > 0.1;
    EXPECT_NEAR(p->a.y(), upper ? 0.2 : 0.0, 0.01);
    const V d = p->b - p->a;
    const bool left_is_up = d.x() > 0;  // the left of a -> b is +y when a -> b points along +x
    EXPECT_EQ(p->free_side, (upper == left_is_up) ? FreeSide::Left : FreeSide::Right);
  }
}

TEST(Extract, RejectsBadConfig) {
  ExtractConfig c;
  c.merge_distance = 0.0;
  EXPECT_THROW(extract_map({}, c), ConfigError);
  c = {};
  c.duplicate_distance = 0.01;
  EXPECT_THROW(extract_map({}, c), ConfigError);
  c = {};
  c.scan.split_tolerance = -1.0;
  EXPECT_THROW(extract_map({}, c), ConfigError);
}

}  // namespace
}  // namespace echoloc
