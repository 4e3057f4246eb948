#pragma once
// Small maps for tests and benchmarks, built from wall polygons with corners and edges derived
// (maps/derive.h), seeded random poses in their free space, and a seeded drive.
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "baselines/mcl/mcl.h"
#include "data/sonar_log.h"
#include "geometry/pose2.h"
#include "maps/feature_map.h"

namespace echoloc::testing {

struct TestScene {
  FeatureMap map;
  std::vector<Eigen::AlignedBox2d> free;  // boxes covering the free space to sample poses from
};

// A w x h rectangular room (two-fold symmetric: a pose and its 180-degree twin look alike).
TestScene rectangle_room(double w = 5.0, double h = 3.5);
// An 8 m x 7 m L-shaped room with a pillar (cylinder) and a display case (a box obstacle).
TestScene l_room();
// A corridor `length` long and 2.2 m wide with irregular door recesses on both sides, closed
// at both ends. About 3.3 features per metre (~200 for 60 m).
TestScene corridor(double length = 14.0, unsigned seed = 7);
// A 10 m x 10 m gallery with four pillars and two display cases (the thesis's Museum).
TestScene gallery();
// nx x ny rooms of `room` metres with walls `wall` thick, each wall between two rooms with a
// door `door` wide at a seeded random place (so no two rooms look alike). About 24 features
// per room (a cross of walls at each inner junction): 2 x 2 rooms ~50, 15 x 15 ~5000.
TestScene room_grid(int nx, int ny, double room = 4.0, double door = 1.0, double wall = 0.15, unsigned seed = 3);

// A seeded drive through l_room() (its waypoints past the pillar and the display case) with the
// ideal simulator (data/simulator.h) and drifting odometry (data/odometry.h's defaults).
SonarLog l_room_drive(unsigned seed = 21);
// The MCL baseline as its tests run it on that drive: 20000 particles, seed 9, the log's range limits.
MclConfig l_room_mcl_config(const SonarLog& log);

// A uniformly drawn pose in the free space, at least `clearance` from every wall and obstacle.
Pose2 random_pose(const TestScene& scene, std::mt19937_64& rng, double clearance = 0.45);

}  // namespace echoloc::testing
