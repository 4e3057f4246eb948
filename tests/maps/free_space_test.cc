// maps/free_space.h: the rasterised free grid agrees with is_free at every cell centre.
#include "maps/free_space.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "geometry/distances.h"
#include "geometry/errors.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

TEST(FreeGrid, AgreesWithIsFreeAtEveryCellCentre) {
  for (const testing::TestScene& scene : {testing::l_room(), testing::gallery(), testing::corridor(20.0)}) {
    const Eigen::AlignedBox2d box = make_scene(scene.map).bounds();
    for (double clearance : {0.0, 0.3}) {
      const FreeGrid g = free_grid(scene.map, box, 0.1, clearance);
      int free = 0;
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          ASSERT_EQ(g.at(i, j), is_free(scene.map, g.centre(i, j), clearance))
              << scene.map.name << " " << i << " " << j;
          free += g.at(i, j);
        }
      EXPECT_GT(free, 100) << scene.map.name;
    }
  }
  EXPECT_FALSE(
      free_grid(testing::l_room().map, Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)), 0.1, 0.0)
          .at(-1, 0));
  EXPECT_THROW(
      free_grid(testing::l_room().map, Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)), 0.0, 0.0),
      ConfigError);
}

TEST(FreeGrid, ClosedWallsAreToldFromOpenOnes) {
  EXPECT_TRUE(walls_closed(testing::l_room().map));
  EXPECT_TRUE(walls_closed(testing::corridor(20.0).map));
  FeatureMap open = testing::l_room().map;
  for (auto it = open.features.begin(); it != open.features.end(); ++it)
    if (it->target.type == TargetType::Plane) {
      open.features.erase(it);  // one wall gone: two ends meet nothing
      break;
    }
  EXPECT_FALSE(walls_closed(open));
  // Without the crossing rule every cell clear of the walls is free, inside or out.
  const FreeGrid g = free_grid(open, make_scene(open).bounds(), 0.1, 0.3, false);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      double nearest = 1e9;
      for (const Feature& f : open.features)
        if (f.target.occludes())
          nearest = std::min(nearest, f.target.type == TargetType::Plane
                                          ? point_segment_distance(g.centre(i, j), f.target.a, f.target.b)
                                          : (g.centre(i, j) - f.target.a).norm() - f.target.radius);
      ASSERT_EQ(g.at(i, j), nearest >= 0.3) << i << " " << j;
    }
}

}  // namespace
}  // namespace echoloc
