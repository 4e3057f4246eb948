// map_server occupancy grids (maps/grid.h, maps/grid_extract.h): the reader's conventions
// (row order, origin with yaw, negate, thresholds, grey walls, PGM and PNG), the bad-input
// corpus, writing and reading back, and the round trip of shipped environments through a grid.
#include "maps/grid.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <png.h>

#include "geometry/distances.h"
#include "geometry/errors.h"
#include "maps/environments.h"
#include "maps/grid_extract.h"
#include "support/bad_inputs.h"
#include "support/scratch.h"

namespace echoloc {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path dir = testing::scratch_path("grids");
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A PGM of the given rows (top row first), with a comment in its header.
void write_pgm(const fs::path& path, const std::vector<std::vector<int>>& rows, int maxval = 255) {
  std::string data = "P5\n# made by grid_test\n" + std::to_string(rows[0].size()) + " " + std::to_string(rows.size()) +
                     "\n" + std::to_string(maxval) + "\n";
  for (const auto& row : rows)
    for (int v : row) data += char(v);
  write_text(path, data);
}

TEST(GridReader, RowsOriginYawAndThresholds) {
  const fs::path dir = scratch();
  // 3 x 2: top row (j = 1) occupied, unknown, free; bottom row (j = 0) free, free, occupied.
  write_pgm(dir / "a.pgm", {{0, 205, 254}, {254, 254, 0}});
  const double yaw = 0.5;
  write_text(dir / "a.yaml", "image: a.pgm\nresolution: 0.1\norigin: [1.0, 2.0, " + std::to_string(yaw) +
                                 "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const GridRead r = read_grid((dir / "a.yaml").string());
  const OccupancyGrid& g = r.grid;
  ASSERT_EQ(g.width, 3);
  ASSERT_EQ(g.height, 2);
  EXPECT_EQ(g.at(0, 1), Cell::Occupied);
  EXPECT_EQ(g.at(1, 1), Cell::Unknown);
  EXPECT_EQ(g.at(2, 1), Cell::Free);
  EXPECT_EQ(g.at(0, 0), Cell::Free);
  EXPECT_EQ(g.at(2, 0), Cell::Occupied);
  EXPECT_EQ(g.at(-1, 0), Cell::Unknown);
  // Cell (2, 1)'s centre: origin + R(yaw) (0.25, 0.15).
  const Eigen::Vector2d expected =
      Eigen::Vector2d(1.0, 2.0) + Eigen::Rotation2Dd(yaw).toRotationMatrix() * Eigen::Vector2d(0.25, 0.15);
  EXPECT_LT((g.centre(2, 1) - expected).norm(), 1e-12);
  EXPECT_EQ(r.report.occupied_used, 0.65);
  EXPECT_NE(r.report.decision.find("as stated"), std::string::npos) << r.report.decision;
  EXPECT_EQ(r.report.free, 3u);
  EXPECT_EQ(r.report.occupied, 2u);

  // negate: 1 swaps the meaning of dark and light; maxval 100 rescales.
  write_pgm(dir / "b.pgm", {{0, 100}}, 100);
  write_text(dir / "b.yaml", "image: b.pgm\nresolution: 0.05\nnegate: 1\n");
  const GridRead b = read_grid((dir / "b.yaml").string());
  EXPECT_EQ(b.grid.at(0, 0), Cell::Free);
  EXPECT_EQ(b.grid.at(1, 0), Cell::Occupied);
  EXPECT_EQ(b.grid.origin.x, 0.0);
}

TEST(GridReader, GreyWallsLowerTheOccupiedThreshold) {
  const fs::path dir = scratch();
  // Unknown fill 205, free 254, walls mid-grey 150 (p = 0.41 < 0.65), one black pixel.
  std::vector<std::vector<int>> rows(20, std::vector<int>(20, 205));
  for (int j = 5; j < 15; ++j)
    for (int i = 5; i < 15; ++i) rows[j][i] = (i == 5 || i == 14 || j == 5 || j == 14) ? 150 : 254;
  rows[0][0] = 0;
  write_pgm(dir / "g.pgm", rows);
  write_text(dir / "g.yaml", "image: g.pgm\nresolution: 0.05\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const GridRead r = read_grid((dir / "g.yaml").string());
  EXPECT_EQ(r.report.unknown_grey, 205);
  EXPECT_EQ(r.report.occupied_stated, 1u);
  EXPECT_EQ(r.report.darker, 37u);
  EXPECT_LT(r.report.occupied_used, 0.65);
  EXPECT_EQ(r.grid.at(5, 10), Cell::Occupied);
  EXPECT_EQ(r.grid.at(10, 10), Cell::Free);
  EXPECT_EQ(r.grid.at(2, 2), Cell::Unknown);
  EXPECT_NE(r.report.decision.find("grey walls"), std::string::npos) << r.report.decision;
}

TEST(GridReader, PngLikePgm) {
  const fs::path dir = scratch();
  const int w = 7, h = 5;
  std::vector<std::uint8_t> rgb(3 * w * h);
  std::vector<std::vector<int>> rows(h, std::vector<int>(w));
  std::mt19937 rng(7);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const int v = std::array{0, 205, 254}[rng() % 3];
      rows[j][i] = v;
      for (int k = 0; k < 3; ++k) rgb[3 * (j * w + i) + k] = std::uint8_t(v);
    }
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = w;
  image.height = h;
  image.format = PNG_FORMAT_RGB;
  ASSERT_TRUE(png_image_write_to_file(&image, (dir / "c.png").c_str(), 0, rgb.data(), 0, nullptr)) << image.message;
  write_pgm(dir / "c.pgm", rows);
  write_text(dir / "png.yaml", "image: c.png\nresolution: 0.05\n");
  write_text(dir / "pgm.yaml", "image: c.pgm\nresolution: 0.05\n");
  EXPECT_EQ(read_grid((dir / "png.yaml").string()).grid.cells, read_grid((dir / "pgm.yaml").string()).grid.cells);
}

TEST(GridReader, WriteThenReadBack) {
  OccupancyGrid g;
  g.width = 13;
  g.height = 9;
  g.resolution = 0.07;
  g.origin = {-3.5, 12.25, -2.0};
  std::mt19937 rng(3);
  for (int k = 0; k < g.width * g.height; ++k) g.cells.push_back(Cell(rng() % 3));
  const fs::path yaml = scratch() / "written.yaml";
  write_grid(g, yaml.string());
  EXPECT_TRUE(fs::exists(scratch() / "written.pgm"));
  const GridRead r = read_grid(yaml.string());
  EXPECT_EQ(r.grid.cells, g.cells);
  EXPECT_EQ(r.grid.width, g.width);
  EXPECT_DOUBLE_EQ(r.grid.resolution, g.resolution);
  EXPECT_DOUBLE_EQ(r.grid.origin.x, g.origin.x);
  EXPECT_DOUBLE_EQ(r.grid.origin.y, g.origin.y);
  EXPECT_DOUBLE_EQ(r.grid.origin.theta, g.origin.theta);
}

TEST(GridReader, LimitsApplyBeforeAllocating) {
  const fs::path dir = scratch();
  write_pgm(dir / "l.pgm", {std::vector<int>(50, 254), std::vector<int>(50, 254)});
  write_text(dir / "l.yaml", "image: l.pgm\nresolution: 0.05\n");
  GridLimits limits;
  limits.max_cells = 99;
  const std::string m = testing::input_error([&] { read_grid((dir / "l.yaml").string(), limits); });
  testing::expect_message(m, (dir / "l.yaml").string(), "image 'l.pgm'", "exceeds the limit of 99 cells");
}

TEST(GridBadInputs, EachIsOneLineNamingFileAndProblem) {
  const std::vector<testing::BadInput> rows = testing::bad_inputs("grid-");
  EXPECT_GE(rows.size(), 10u);
  for (const testing::BadInput& f : rows) {
    const std::string path = testing::kBadInputs + "/" + f.file;
    SCOPED_TRACE(f.file);
    testing::expect_message(testing::input_error([&] { read_grid(path); }), path, f.where, f.problem);
  }
  testing::expect_table_covers_every_file("grid-");
  EXPECT_NO_THROW(read_grid(testing::kBadInputs + "/../good-grid.yaml"));
}

// Shipped environments through a 5 cm grid and back: every stretch of every wall (away from its
// ends, where a junction's corner is drawn in cells) lies within one cell of an extracted wall
// parallel to it, and every extracted wall lies within one cell of a wall of the environment.
TEST(GridRoundTrip, EnvironmentWallsComeBackWithinOneCell) {
  for (const std::string name : {"box", "museum", "building5"}) {
    SCOPED_TRACE(name);
    const FeatureMap map = make_environment(name).map;
    const double cell = 0.05;
    const OccupancyGrid grid = rasterize(map, cell);
    const GridExtraction ex = extract_grid(grid);
    std::vector<const Target*> original, extracted;
    for (const Feature& f : map.features)
      if (f.target.type == TargetType::Plane) original.push_back(&f.target);
    for (const Feature& f : ex.map.features)
      if (f.target.type == TargetType::Plane) extracted.push_back(&f.target);
    auto within = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& dir, const std::vector<const Target*>& walls) {
      for (const Target* w : walls) {
        const Eigen::Vector2d d = (w->b - w->a).normalized();
        if (std::abs(d.x() * dir.y() - d.y() * dir.x()) < std::sin(5.0 * std::numbers::pi / 180.0) &&
            point_segment_distance(p, w->a, w->b) <= cell + 1e-9)
          return true;
      }
      return false;
    };
    int samples = 0, missed = 0;
    for (const Target* w : original) {
      const Eigen::Vector2d d = (w->b - w->a).normalized();
      const double length = (w->b - w->a).norm();
      for (double s = 4 * cell; s <= length - 4 * cell; s += cell) {
        ++samples;
        if (!within(w->a + s * d, d, extracted)) {
          ++missed;
          ADD_FAILURE() << "wall " << w->a.transpose() << " -> " << w->b.transpose() << " at " << s << " m";
          break;
        }
      }
    }
    EXPECT_GT(samples, 10);
    for (const Target* w : extracted) {
      const Eigen::Vector2d d = (w->b - w->a).normalized();
      EXPECT_TRUE(within(w->a + 0.5 * (w->b - w->a), d, original))
          << "extracted wall " << w->a.transpose() << " -> " << w->b.transpose() << " is not in the map";
    }
    EXPECT_GE(ex.stats.coverage(), 0.95);
  }
}

// The grid's free cells go with the extracted map (step 7) and come back out of rasterize: a
// map of one room read from a grid that saw only part of the room free keeps that part, not
// the room its walls close.
TEST(GridRoundTrip, FreeSpaceGoesWithTheMapAndBackToTheGrid) {
  const FeatureMap box = make_environment("box").map;
  OccupancyGrid grid = rasterize(box, 0.05);
  std::size_t known_free = 0;
  for (int j = 0; j < grid.height; ++j)
    for (int i = 0; i < grid.width; ++i) {
      Cell& c = grid.cells[std::size_t(j) * grid.width + i];
      if (c == Cell::Free && i > grid.width / 2 && j > grid.height / 2) c = Cell::Unknown;  // never seen
      known_free += c == Cell::Free;
    }
  const GridExtraction ex = extract_grid(grid);
  const Ground& g = ex.map.free_space;
  ASSERT_FALSE(g.empty());
  EXPECT_EQ(g.free_cells(), known_free);
  for (int j = 0; j < grid.height; ++j)
    for (int i = 0; i < grid.width; ++i)
      EXPECT_EQ(g.holds(grid.centre(i, j)), grid.at(i, j) == Cell::Free) << i << "," << j;
  const OccupancyGrid back = rasterize(ex.map, 0.05);
  std::size_t agree = 0, free_back = 0;
  for (int j = 0; j < back.height; ++j)
    for (int i = 0; i < back.width; ++i) {
      if (back.at(i, j) != Cell::Free) continue;
      ++free_back;
      agree += g.holds(back.centre(i, j));
    }
  EXPECT_EQ(agree, free_back);  // nothing the grid did not call free
  EXPECT_GE(double(free_back), 0.9 * double(known_free));
}

}  // namespace
}  // namespace echoloc
