// `echoloc local-map`: the local feature map fused from frames A..B of a log (local_mapping/).
#include <boost/program_options.hpp>

#include "cli/command.h"
#include "cli/defaults.h"
#include "cli/options.h"
#include "data/observations.h"
#include "data/sonar_log.h"
#include "geometry/errors.h"
#include "local_mapping/local_map.h"
#include "maps/feature_map.h"

namespace echoloc {
namespace po = boost::program_options;

int local_map(const std::vector<std::string>& args, Context& ctx) {
  LocalMapConfig c;
  double beta_deg = c.beta / LocalMapConfig::kDeg;
  po::options_description desc("echoloc local-map");
  // clang-format off
  desc.add_options()("log", po::value<std::string>(), "sonar log (echoloc-log/1)")
      ("frames", po::value<std::string>(), "A:B: fuse frames A..B, in the robot frame at B")
      ("out", po::value<std::string>(), "output feature map (echoloc-map/1)")
      ("beta-deg", defaulted(&beta_deg), "visibility angle beta, full width, degrees (Eq. 3.2)")
      ("range-tolerance", defaulted(&c.range_tolerance), "metres: a return agrees with a feature this close ...")
      ("range-tolerance-per-metre", defaulted(&c.range_tolerance_per_metre), "... plus this much per metre of range ...")
      ("drift-per-metre", defaulted(&c.drift_per_metre), "... plus this much per metre travelled since the return")
      ("max-range", po::value<double>(), "metres: longer returns are not fused (default: the smaller of 8 and the log's max_range)")
      ("min-support", defaulted(&c.min_support), "fewest returns explained by a feature (>= 3)")
      ("min-view-baseline", defaulted(&c.min_view_baseline), "metres: a feature's views must be spread this far");
  // clang-format on
  po::variables_map vm;
  if (!parse("echoloc local-map --log L --frames A:B --out MAP.json [options]", desc, args, vm, ctx)) return 0;
  const SonarLog log = read_log(required(vm, "log"));
  const FrameRange range = parse_frames(required(vm, "frames"));
  const std::string out = required(vm, "out");
  c.beta = beta_deg * LocalMapConfig::kDeg;
  c.max_range = vm.count("max-range") ? vm["max-range"].as<double>() : std::min(c.max_range, log.max_range);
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
