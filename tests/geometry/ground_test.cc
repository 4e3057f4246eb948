// geometry/ground.h: where the robot can stand. holds() follows the raster's pose, grown()
// reaches the margin (within the chamfer distance's error) and no further, moved() carries the
// ground with its map, and bad rasters are refused.
#include "geometry/ground.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/errors.h"

namespace echoloc {
namespace {

// One free cell in the middle of a 41 x 41 raster of 0.1 m cells at `origin`.
Ground one_cell(const Pose2& origin) {
  std::vector<GroundCell> cells(41 * 41, GroundCell::Unknown);
  cells[20 * 41 + 20] = GroundCell::Free;
  return Ground(origin, 0.1, 41, 41, cells);
}

TEST(Ground, AnEmptyGroundHoldsEveryPoint) {
  const Ground g;
  EXPECT_TRUE(g.empty());
  EXPECT_TRUE(g.holds({1e6, -1e6}));
  EXPECT_TRUE(g.grown(1.0).empty());
}

TEST(Ground, HoldsTheFreeCellsOfATurnedRaster) {
  const Pose2 origin{3.0, -1.0, 0.7};
  const Ground g = one_cell(origin);
  const Eigen::Vector2d c = g.centre(20, 20);
  EXPECT_TRUE(g.holds(c));
  EXPECT_TRUE(g.holds(c + Eigen::Vector2d(0.04 * std::cos(0.7), 0.04 * std::sin(0.7))));
  // One cell along the raster's own x axis is no longer free; along the map's x it may be.
  EXPECT_FALSE(g.holds(c + Eigen::Vector2d(0.1 * std::cos(0.7), 0.1 * std::sin(0.7))));
  EXPECT_FALSE(g.holds(origin.translation() - Eigen::Vector2d(0.01, 0.01)));
  EXPECT_EQ(g.free_cells(), 1u);
}

TEST(Ground, GrowsByItsMarginInEveryDirection) {
  const Ground g = one_cell(Pose2{0.0, 0.0, 0.3});
  const Eigen::Vector2d c = g.centre(20, 20);
  for (const double margin : {0.0, 0.35, 0.8, 1.5}) {
    const Ground grown = g.grown(margin);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
    for (int k = 0; k < 200; ++k) {
      const double a = angle(rng);
      const Eigen::Vector2d u(std::cos(a), std::sin(a));
      // A cell is held when its centre is within the margin of the free cell's centre (3-4
      // chamfer: within 8 % of the Euclidean distance); a point then lies up to half a cell's
      // diagonal from its cell's centre.
      const double slack = 0.08 * margin + 0.0708;
      EXPECT_TRUE(grown.holds(c + (margin - slack) * u) || margin - slack < 0.0) << margin << " at " << a;
      EXPECT_FALSE(grown.holds(c + (margin + 0.08 * margin + 0.0708 + 1e-6) * u)) << margin << " at " << a;
    }
  }
  EXPECT_THROW((void)g.grown(-0.1), ConfigError);
  EXPECT_THROW((void)g.grown(std::nan("")), ConfigError);
}

TEST(Ground, MovesWithItsMap) {
  const Ground g = one_cell(Pose2{1.0, 2.0, 0.0});
  const Pose2 pose{-4.0, 3.0, 1.2};
  const Ground m = g.moved(pose);
  EXPECT_TRUE(m.holds(pose.transform(g.centre(20, 20))));
  EXPECT_FALSE(m.holds(g.centre(20, 20)));
  EXPECT_NEAR((m.centre(20, 20) - pose.transform(g.centre(20, 20))).norm(), 0.0, 1e-12);
}

// A 20 x 10 raster of 0.1 m cells: free, with an occupied wall at column 10 and unknown cells
// from column 15 on.
Ground walled() {
  std::vector<GroundCell> cells(200, GroundCell::Free);
  for (int j = 0; j < 10; ++j) {
    cells[std::size_t(j) * 20 + 10] = GroundCell::Occupied;
    for (int i = 15; i < 20; ++i) cells[std::size_t(j) * 20 + i] = GroundCell::Unknown;
  }
  return Ground(Pose2{}, 0.1, 20, 10, cells);
}

TEST(Ground, TellsWallsFromGroundItNeverSaw) {
  const Ground g = walled();
  EXPECT_EQ(g.at({0.55, 0.5}), GroundCell::Free);
  EXPECT_EQ(g.at({1.05, 0.5}), GroundCell::Occupied);
  EXPECT_EQ(g.at({1.75, 0.5}), GroundCell::Unknown);
  EXPECT_EQ(g.at({-1.0, 0.5}), GroundCell::Unknown);  // outside the raster
  EXPECT_EQ(Ground().at({5.0, 5.0}), GroundCell::Free);
  EXPECT_TRUE(g.crosses_wall({0.55, 0.5}, {1.35, 0.55}));   // through the wall
  EXPECT_TRUE(g.crosses_wall({1.35, 0.05}, {0.55, 0.95}));  // back, diagonally
  EXPECT_TRUE(g.crosses_wall({0.55, 0.5}, {1.02, 0.5}));    // ending in it
  EXPECT_FALSE(g.crosses_wall({0.15, 0.15}, {0.95, 0.85}));  // beside it
  EXPECT_FALSE(g.crosses_wall({1.15, 0.5}, {1.95, 0.9}));    // onto unknown ground, no wall between
  EXPECT_FALSE(g.crosses_wall({0.5, 0.5}, {0.5, 0.5}));
  EXPECT_FALSE(Ground().crosses_wall({0.0, 0.0}, {10.0, 10.0}));
  // Ends outside the raster: clipped to it, far or not finite.
  EXPECT_TRUE(g.crosses_wall({-5.0, 0.5}, {5.0, 0.5}));
  EXPECT_TRUE(g.crosses_wall({1e6, 0.5}, {-1e6, 0.5}));
  (void)g.crosses_wall({1e300, 0.5}, {-1e300, 0.5});  // no cast out of range, no walk of 1e301 cells
  EXPECT_FALSE(g.crosses_wall({-5.0, 3.0}, {5.0, 3.0}));  // above it
  EXPECT_FALSE(g.crosses_wall({std::nan(""), 0.5}, {5.0, 0.5}));
  // Growing holds points near free cells, whatever lies there, and keeps every cell's state.
  const Ground grown = g.grown(0.3);
  EXPECT_TRUE(grown.holds({1.05, 0.5}));
  EXPECT_TRUE(grown.holds({1.65, 0.5}));
  EXPECT_FALSE(grown.holds({1.95, 0.5}));
  EXPECT_EQ(grown.at({1.05, 0.5}), GroundCell::Occupied);
  EXPECT_EQ(grown.at({1.95, 0.5}), GroundCell::Unknown);
  EXPECT_TRUE(grown.crosses_wall({0.55, 0.5}, {1.35, 0.55}));
}

TEST(Ground, RefusesBadRasters) {
  EXPECT_THROW(Ground(Pose2{}, 0.0, 2, 2, std::vector<GroundCell>(4)), ConfigError);
  EXPECT_THROW(Ground(Pose2{}, std::nan(""), 2, 2, std::vector<GroundCell>(4)), ConfigError);
  EXPECT_THROW(Ground(Pose2{std::nan(""), 0.0, 0.0}, 0.1, 2, 2, std::vector<GroundCell>(4)), ConfigError);
  EXPECT_THROW(Ground(Pose2{}, 0.1, -1, 2, std::vector<GroundCell>(4)), ConfigError);
  EXPECT_THROW(Ground(Pose2{}, 0.1, 2, 2, std::vector<GroundCell>(3)), ConfigError);
}

}  // namespace
}  // namespace echoloc
