// echoloc map rasterize: a ROS map_server occupancy grid (YAML + PGM) of a feature map
// (maps/grid_extract.h), so an Echoloc map can feed AMCL or nav2; prints one JSON line.
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "data/carmen.h"
#include "data/laser_points.h"
#include "maps/feature_map.h"
#include "maps/grid.h"
#include "maps/grid_extract.h"
#include "relocation/grid_fit.h"

namespace echoloc {
namespace po = boost::program_options;

int map_rasterize(const std::vector<std::string>& args, Context& ctx) {
  double resolution = 0.05, margin = 1.0;
  po::options_description desc("echoloc map rasterize");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map (echoloc-map/1)")
      ("resolution", po::value(&resolution)->default_value(resolution), "metres per cell")
      ("margin", po::value(&margin)->default_value(margin), "metres of unknown cells around the map's features")
      ("out", po::value<std::string>(), "output YAML; the PGM is written beside it (same name, .pgm)");
  // clang-format on
  po::variables_map vm;
  if (!parse("echoloc map rasterize --map MAP --resolution R --out OUT.yaml", desc, args, vm, ctx)) return 0;
  if (!(resolution > 0.0)) throw UsageError("--resolution must be positive");
  if (!(margin >= 0.0)) throw UsageError("--margin must be zero or more");
  const std::string out = required(vm, "out");
  const OccupancyGrid grid = rasterize(read_map(required(vm, "map")), resolution, margin);
  write_grid(grid, out);
  std::size_t counts[3] = {0, 0, 0};
  for (Cell c : grid.cells) ++counts[int(c)];
  nlohmann::ordered_json j{{"grid", out},
                           {"width", grid.width},
                           {"height", grid.height},
                           {"resolution", grid.resolution},
                           {"origin", {grid.origin.x, grid.origin.y, grid.origin.theta}},
                           {"free", counts[0]},
                           {"occupied", counts[1]},
                           {"unknown", counts[2]}};
  ctx.out << j.dump() << "\n";
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

nlohmann::json dense_fit(const std::string& grid_path, const std::string& carmen, int every, const Pose2& initial) {
  const GridRead grid = read_grid(grid_path);
  const CarmenLog log = read_carmen(carmen);
  std::vector<Eigen::Vector2d> points;
  for (std::size_t k = 0; k < log.scans.size(); k += std::size_t(every)) {
    const ScanPoints s = laser_points(log.scans[k], log.scans[k].pose, 0.05, 20.0);
    points.insert(points.end(), s.points.begin(), s.points.end());
  }
  nlohmann::ordered_json out;
  for (const bool scaled : {false, true}) {
    GridFitConfig c;
    c.fit_scale = scaled;
    const GridFit f = fit_grid(grid.grid, points, initial, c);
    out[scaled ? "scaled" : "rigid"] = {
        {"x", f.pose.x},      {"y", f.pose.y},      {"theta", f.pose.theta},
        {"scale", f.scale},   {"rms", f.rms},       {"pairs", f.pairs},
        {"points", f.points}, {"rounds", f.rounds}, {"resolution", grid.grid.resolution * f.scale}};
  }
  return out;
}

}  // namespace echoloc
