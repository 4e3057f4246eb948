// Registration at building scale: the dense fit of points to an occupancy grid
// (relocation/grid_fit.h) recovers a known transform and scale, and map-vs-map alignment with
// pair_features (relocation/align.h) places a whole-building map (the shipped Intel laser map,
// 860 features) in a copy of itself moved and scaled by 1 %, or moved with 10 % of its features
// dropped, completely (its time is a benchmark: tests/bench/align_bench.cc); and the Intel
// lab's real SLAM grid lands where the log's own laser points put it.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "data/sonar_log.h"
#include "maps/environments.h"
#include "maps/feature_map.h"
#include "maps/grid_extract.h"
#include "relocation/align.h"
#include "relocation/grid_fit.h"

namespace echoloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(GridFit, RecoversTransformAndScale) {
  const OccupancyGrid grid = rasterize(make_environment("museum").map, 0.05);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (const double scale : {1.0, 1.01}) {
    SCOPED_TRACE(scale);
    const Pose2 truth{3.0, -7.5, 0.6};
    std::vector<Eigen::Vector2d> points;  // occupied cell centres in the other frame, noisy
    for (int j = 0; j < grid.height; ++j)
      for (int i = 0; i < grid.width; ++i)
        if (grid.at(i, j) == Cell::Occupied && rng() % 3 == 0) {
          const Eigen::Vector2d p = scale * Eigen::Rotation2Dd(truth.theta).toRotationMatrix() * grid.centre(i, j);
          points.push_back(p + truth.translation() + Eigen::Vector2d(noise(rng), noise(rng)));
        }
    GridFitConfig c;
    c.fit_scale = scale != 1.0;
    const GridFit f = fit_grid(grid, points, {truth.x + 0.2, truth.y - 0.15, truth.theta + 2.0 * kDeg}, c);
    EXPECT_NEAR(f.pose.theta, truth.theta, 0.1 * kDeg);
    EXPECT_NEAR(f.scale, scale, 0.002);
    const Eigen::Vector2d centre = grid.centre(grid.width / 2, grid.height / 2);  // error where the map is
    const Eigen::Vector2d got = f.scale * (Eigen::Rotation2Dd(f.pose.theta) * centre) + f.pose.translation();
    const Eigen::Vector2d want = scale * (Eigen::Rotation2Dd(truth.theta) * centre) + truth.translation();
    EXPECT_LT((got - want).norm(), 0.02);
    EXPECT_LT(f.rms, 0.03);
  }
}

FeatureMap moved(const FeatureMap& map, const Pose2& by, double scale, double drop, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FeatureMap out = echoloc::moved(map, by, scale);
  std::erase_if(out.features, [&](const Feature&) { return u(rng) < drop; });
  return out;
}

TEST(BuildingScaleAlignment, CompleteFastAndRight) {
  const FeatureMap global = read_map(std::string(ECHOLOC_SOURCE_DIR) + "/maps/real/intel_real.json");
  ASSERT_GT(global.features.size(), 800u);
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Feature& f : global.features) centre += f.target.a / double(global.features.size());
  struct Case {
    Pose2 by;
    double scale, drop;
  };
  for (const Case& k : {Case{{3.0, -2.0, 0.4}, 1.01, 0.0}, Case{{-5.0, 4.0, -1.2}, 1.0, 0.1}}) {
    SCOPED_TRACE(k.scale);
    const FeatureMap local = moved(global, k.by, k.scale, k.drop, 5);
    AlignConfig c;
    c.pair_features = 30;
    const RelocationResult r = align(global, local, c);
    EXPECT_TRUE(r.complete);
    ASSERT_FALSE(r.solutions.empty());
    const Solution& best = r.solutions.front();
    EXPECT_GT(best.matches, int(local.features.size()) / 2);
    // The local map's image of the building's centre, carried back, lands on the centre.
    const Eigen::Vector2d there = k.by.transform(k.scale * centre);
    EXPECT_LT((best.pose.transform(there) - centre).norm(), k.scale == 1.0 ? 0.02 : 0.3);
    EXPECT_NEAR(wrap_angle(best.pose.theta + k.by.theta), 0.0, 0.3 * kDeg);
    // Fewer generators give the same answer.
    c.pair_features = 15;
    const RelocationResult fewer = align(global, local, c);
    ASSERT_FALSE(fewer.solutions.empty());
    EXPECT_LT((fewer.solutions.front().pose.transform(there) - best.pose.transform(there)).norm(), 0.02);
  }
}

// A floor on real data: the feature map extracted from the Intel lab's SLAM grid (another
// mapper's drawing of the building, maps/real/intel_grid.json; its source in
// maps/real/README.md), rescaled by the resolution the data give, lands where an independent
// dense fit of the Intel log's laser points to the grid's occupied cells puts it, within 0.10 m
// and 1 deg at the grid's centre; and the log's true poses stand on its free space there. The
// reference is that fit's "scaled" answer (`echoloc align --fit-grid --fit-carmen`,
// scripts/grids-report.sh, docs/grid-relocation.md): resolution 0.050485 m for the stated
// 0.05, pose (-22.0909, -24.3560, -0.218881). Measured: 0.045 m and 0.09 deg.
TEST(BuildingScaleAlignment, TheIntelGridLandsWhereTheLogsLaserPointsPutIt) {
  const std::string root = ECHOLOC_SOURCE_DIR;
  const FeatureMap laser = read_map(root + "/maps/real/intel_real.json");
  const double scale = 0.05048451974123308 / 0.05;
  const FeatureMap grid = moved(read_map(root + "/maps/real/intel_grid.json"), Pose2{}, scale);
  ASSERT_FALSE(grid.free_space.empty());
  AlignConfig c;
  c.pair_features = 30;
  const RelocationResult r = align(laser, grid, c);
  EXPECT_TRUE(r.complete);
  ASSERT_FALSE(r.solutions.empty());
  const Pose2 got = r.solutions.front().pose, want{-22.090865574574373, -24.35599964330386, -0.21888102860148997};
  const Eigen::Vector2d centre = scale * Eigen::Vector2d(888 * 0.05 / 2, 848 * 0.05 / 2);
  EXPECT_LT((got.transform(centre) - want.transform(centre)).norm(), 0.10);
  EXPECT_LT(std::abs(wrap_angle(got.theta - want.theta)), 1.0 * kDeg);
  EXPECT_GT(r.solutions.front().matches, 200);
  const Ground ground = moved(grid, got).free_space.grown(kGroundMargin);
  const SonarLog log = read_log(root + "/data/real/intel-sonar.json");
  int off = 0;
  for (const Frame& f : log.frames) off += !ground.holds(f.truth->translation());
  EXPECT_EQ(off, 0);
}

}  // namespace
}  // namespace echoloc
