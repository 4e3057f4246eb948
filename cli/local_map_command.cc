// `echoloc local-map`: the local feature map fused from frames A..B of a log (local_mapping/).
#include <boost/program_options.hpp>

#include "cli/command.h"
#include "cli/config_file.h"
#include "cli/local_map_options.h"
#include "cli/options.h"
#include "data/observations.h"
#include "data/sonar_log.h"
#include "geometry/errors.h"
#include "local_mapping/local_map.h"
#include "maps/feature_map.h"

namespace echoloc {
namespace po = boost::program_options;

int local_map(const std::vector<std::string>& args, Context& ctx) {
  LocalMapOptions lo;
  po::options_description desc("echoloc local-map");
  // clang-format off
  desc.add_options()("log", po::value<std::string>(), "sonar log (echoloc-log/1)")
      ("frames", po::value<std::string>(), "A:B: fuse frames A..B, in the robot frame at B")
      ("out", po::value<std::string>(), "output feature map (echoloc-map/1)");
  // clang-format on
  desc.add(lo.describe());
  desc.add(config_option({"local-map"}));
  po::variables_map vm;
  if (!parse("echoloc local-map --log L --frames A:B --out MAP.json [options]", desc, args, vm, ctx)) return 0;
  const SonarLog log = read_log(required(vm, "log"));
  const FrameRange range = parse_frames(required(vm, "frames"));
  const std::string out = required(vm, "out");
  const LocalMapConfig c = lo.config(vm, log);
  const std::vector<Observation> obs = observations(log, range.first, range.last);
  const LocalMap local = build_local_map(obs, c);
  if (local.features.empty())  // echoloc-map/1 holds at least one feature
    throw InputError(required(vm, "log") + ": frames " + std::to_string(range.first) + ":" +
                     std::to_string(range.last) + ": no feature could be fused from " + std::to_string(obs.size()) +
                     " returns (each needs " + std::to_string(c.min_support) + " agreeing returns seen from " +
                     std::to_string(c.min_view_baseline) + " m apart)");
  write_map(local.feature_map("local map of frames " + std::to_string(range.first) + ":" + std::to_string(range.last)),
            out);
  return 0;
}

}  // namespace echoloc
