// echoloc map move: a feature map (and its free space) placed in another frame by a pose and a
// scale (maps/feature_map.h's moved): an occupancy grid's map put in a log's frame by the pose
// `echoloc align` found, its stated resolution corrected by the scale the data gave. Prints one
// JSON line.
#include <cmath>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "maps/feature_map.h"
#include "maps/json_support.h"

namespace echoloc {
namespace po = boost::program_options;

int map_move(const std::vector<std::string>& args, Context& ctx) {
  double scale = 1.0;
  po::options_description desc("echoloc map move");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map (echoloc-map/1)")
      ("pose", po::value<std::string>(), "X,Y,THETA (metres, radians): where the map's origin goes, as align prints it")
      ("scale", po::value(&scale)->default_value(scale), "every coordinate multiplied by this first (e.g. true / stated resolution)")
      ("out", po::value<std::string>(), "output feature map");
  // clang-format on
  po::variables_map vm;
  if (!parse("echoloc map move --map MAP --pose X,Y,THETA [--scale S] --out OUT", desc, args, vm, ctx)) return 0;
  if (!(scale > 0.0) || !std::isfinite(scale)) throw UsageError("--scale must be positive");
  const std::vector<double> p = numbers(required(vm, "pose"), 3, "pose");
  const std::string out = required(vm, "out");
  const FeatureMap map = moved(read_map(required(vm, "map")), Pose2{p[0], p[1], p[2]}, scale);
  const std::string text = to_json(map);
  (void)parse_map(text, out);  // what it writes must read back (coordinate limits): else one line, nothing written
  json_support::write_file(out, text);
  nlohmann::ordered_json j{{"map", out},
                           {"features", map.features.size()},
                           {"pose", {p[0], p[1], p[2]}},
                           {"scale", scale},
                           {"free_space", !map.free_space.empty()}};
  ctx.out << j.dump() << "\n";
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

}  // namespace echoloc
