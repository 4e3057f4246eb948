// maps/free_space.h: the rasterised free grid agrees with is_free at every cell centre.
#include "maps/free_space.h"

#include <gtest/gtest.h>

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
          ASSERT_EQ(g.at(i, j), is_free(scene.map, g.centre(i, j), clearance)) << scene.map.name << " " << i << " " << j;
          free += g.at(i, j);
        }
      EXPECT_GT(free, 100) << scene.map.name;
    }
  }
  EXPECT_FALSE(free_grid(testing::l_room().map, Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)), 0.1, 0.0).at(-1, 0));
  EXPECT_THROW(free_grid(testing::l_room().map, Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)), 0.0, 0.0), ConfigError);
}

}  // namespace
}  // namespace echoloc
