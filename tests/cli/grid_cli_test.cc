// `echoloc map rasterize` and `echoloc map extract --grid` end to end: a shipped environment
// written as a map_server grid (YAML + PGM) and extracted again, the figures printed as one JSON
// line, and bad usage failing with one line on stderr (exit 2; bad grids, exit 1, are the
// grid-* rows of tests/data/bad/, run by cli_test.cc).
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "maps/feature_map.h"
#include "maps/grid.h"
#include "support/scratch.h"
#include "support/subprocess.h"

namespace echoloc {
namespace {

namespace fs = std::filesystem;
using testing::ProcessOutcome;

fs::path scratch(const std::string& name) { return testing::scratch_path(name); }

ProcessOutcome run(const std::vector<std::string>& args) {
  return testing::run_process(ECHOLOC_BINARY, args, std::chrono::seconds(60));
}

TEST(GridCli, RasterizeThenExtract) {
  const std::string env = std::string(ECHOLOC_SOURCE_DIR) + "/maps/environments/museum.json";
  const std::string yaml = scratch("museum grid.yaml").string(), map = scratch("museum.json").string();
  const std::string svg = scratch("museum.svg").string();
  const ProcessOutcome w = run({"map", "rasterize", "--map", env, "--resolution", "0.05", "--out", yaml});
  ASSERT_EQ(w.code, 0) << w;
  const nlohmann::json jw = nlohmann::json::parse(w.out);
  EXPECT_EQ(jw["resolution"], 0.05);
  EXPECT_GT(jw["occupied"].get<int>(), 1000);
  EXPECT_TRUE(fs::exists(scratch("museum grid.pgm")));
  const GridRead g = read_grid(yaml);
  EXPECT_EQ(g.grid.width, jw["width"].get<int>());

  const ProcessOutcome r = run({"map", "extract", "--grid", yaml, "--out", map, "--svg", svg});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.err, "") << r;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"planes", "corners", "edges", "cylinders", "features", "coverage", "elapsed_ms", "peak_mb",
                          "decision", "boundary_cells"})
    EXPECT_TRUE(j.contains(key)) << key << " in " << r.out;
  EXPECT_EQ(j["cylinders"], 4);  // the gallery's four pillars
  EXPECT_GE(j["coverage"].get<double>(), 0.95);
  const FeatureMap extracted = read_map(map);
  EXPECT_EQ(extracted.features.size(), j["features"].get<std::size_t>());
  EXPECT_EQ(extracted.free_space.free_cells(), jw["free"].get<std::size_t>());  // the grid's free cells
  EXPECT_TRUE(fs::exists(svg));

  // map move: the map and its free space placed by a pose and a scale, as align's answer.
  const std::string placed = scratch("museum placed.json").string();
  const ProcessOutcome m = run({"map", "move", "--map", map, "--pose", "3,-2,0.5", "--scale", "1.01", "--out", placed});
  ASSERT_EQ(m.code, 0) << m;
  const nlohmann::json jm = nlohmann::json::parse(m.out);
  EXPECT_EQ(jm["features"], j["features"]);
  EXPECT_EQ(jm["free_space"], true);
  const FeatureMap after = read_map(placed);
  const Pose2 pose{3.0, -2.0, 0.5};
  ASSERT_EQ(after.features.size(), extracted.features.size());
  for (std::size_t i = 0; i < after.features.size(); ++i)
    EXPECT_LT((after.features[i].target.a - pose.transform(1.01 * extracted.features[i].target.a)).norm(), 1e-9) << i;
  EXPECT_NEAR(after.free_space.cell(), 1.01 * extracted.free_space.cell(), 1e-12);
  const Eigen::Vector2d c = extracted.free_space.centre(40, 40);
  EXPECT_EQ(after.free_space.holds(pose.transform(1.01 * c)), extracted.free_space.holds(c));
}

TEST(GridCli, BadUsage) {
  const std::string good = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data/good-grid.yaml";
  const std::string map = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data/good-map.json";
  for (const auto& [args, mentions] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"map", "extract", "--grid", good, "--carmen", good, "--out", scratch("x.json").string()}, "exactly one"},
           {{"map", "rasterize", "--map", map, "--resolution", "0", "--out", scratch("x.yaml").string()},
            "--resolution"},
           {{"map", "rasterize", "--map", map, "--resolution", "0.05"}, "--out"},
           {{"map", "move", "--map", map, "--pose", "1,2", "--out", scratch("x.json").string()}, "--pose"},
           {{"map", "move", "--map", map, "--pose", "1,2,0", "--scale", "0", "--out", scratch("x.json").string()},
            "--scale"},
           {{"map", "move", "--map", map, "--pose", "1,2,0"}, "--out"},
       }) {
    testing::expect_failure(run(args), 2, mentions);
  }
  // A pose that carries the map beyond the coordinate limit: one line, exit 1, nothing written.
  const std::string far = scratch("far.json").string();
  testing::expect_failure(run({"map", "move", "--map", map, "--pose", "2e6,0,0", "--out", far}), 1,
                          "exceeds the coordinate limit");
  EXPECT_FALSE(fs::exists(far));
}

}  // namespace
}  // namespace echoloc
