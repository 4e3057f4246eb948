// echoloc import carmen: a sonar log (echoloc-log/1) derived from a CARMEN laser log: the
// pseudo-sonar of data/pseudo_sonar.h, truth from the log's (corrected) poses and odometry
// drifting from the truth as data/odometry.h models it.
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/defaults.h"
#include "data/pseudo_sonar.h"
#include "data/rings.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

// What `import carmen` prints: the log's size, its share of echoes and the echoes of each kind.
nlohmann::ordered_json figures(const SonarLog& log, const PseudoSonarCounts& counts, const std::string& out) {
  std::size_t echoes = 0;
  for (const Frame& f : log.frames)
    for (const auto& r : f.ranges) echoes += r.has_value();
  nlohmann::ordered_json j{{"log", out},
                           {"frames", log.frames.size()},
                           {"sensors", log.sensors.size()},
                           {"echoes", echoes},
                           {"echo_fraction", double(echoes) / double(log.frames.size() * log.sensors.size())}};
  for (std::size_t k = 1; k < counts.by_kind.size(); ++k)
    j[to_string(static_cast<PseudoEchoKind>(k))] = counts.by_kind[k];
  return j;
}

// Whether args[0] names an import format (UsageError if not); false after printing the
// formats for --help.
bool format_given(const std::vector<std::string>& args, Context& ctx) {
  if (args.empty()) throw UsageError("missing import format (carmen; try echoloc import --help)");
  if (args[0] == "--help" || args[0] == "-h") {
    ctx.out << "usage: echoloc import carmen --in FILE --out LOG [options]\n\n"
               "  carmen   pseudo-sonar log (echoloc-log/1) from a CARMEN laser log (plain or .gz)\n";
    return false;
  }
  if (args[0] != "carmen") throw UsageError("unknown import format '" + args[0] + "' (expected carmen)");
  return true;
}

}  // namespace

int import_command(const std::vector<std::string>& args, Context& ctx) {
  if (!format_given(args, ctx)) return 0;
  PseudoSonarConfig c;
  OdometryConfig odo;
  std::string ring_name = "b21", odometry = "default";
  std::uint64_t seed = 1;
  int every = 1, offset = 0;
  constexpr double deg = PseudoSonarConfig::kDeg;
  double plane = c.plane_beta / deg, corner = c.corner_beta / deg, edge = c.edge_beta / deg;
  double cylinder = c.cylinder_beta / deg, clutter = c.clutter_beta / deg, view = c.view_beta / deg;
  po::options_description desc("echoloc import carmen");
  // clang-format off
  desc.add_options()("in", po::value<std::string>(), "CARMEN laser log (plain or .gz); its poses are the truth")
      ("out", po::value<std::string>(), "output sonar log (echoloc-log/1)")
      ("ring", defaulted(&ring_name),
       "sensor ring: b21, pioneer or nomad (only sensors whose widest cone is inside the laser's view are kept)")
      ("every", defaulted(&every), "one frame per N-th scan ...")
      ("offset", defaulted(&offset), "... starting at this one")
      ("seed", defaulted(&seed), "random seed (range noise, odometry)")
      ("odometry", defaulted(&odometry), "default (drifting, data/odometry.h) or perfect")
      ("min-range", defaulted(&c.min_range), "metres: sonar minimum range")
      ("max-range", defaulted(&c.max_range), "metres: sonar maximum range")
      ("laser-max-range", defaulted(&c.laser_max_range), "metres: laser readings at or beyond are no return")
      ("view-beta-deg", defaulted(&view),
       "degrees: a sensor is kept if this cone around its axis lies inside the laser's view")
      ("plane-beta-deg", defaulted(&plane), "degrees: full cone within which a wall's perpendicular is heard")
      ("corner-beta-deg", defaulted(&corner), "degrees: ... a corner")
      ("edge-beta-deg", defaulted(&edge), "degrees: ... an edge or free end")
      ("cylinder-beta-deg", defaulted(&cylinder), "degrees: ... a pillar")
      ("clutter-beta-deg", defaulted(&clutter), "degrees: ... clutter (people, furniture)")
      ("edge-max-range", defaulted(&c.edge_max_range), "metres: edges are not heard farther")
      ("clutter-max-range", defaulted(&c.clutter_max_range), "metres: clutter is not heard farther")
      ("range-sigma", defaulted(&c.range_sigma), "metres: added range noise at zero range")
      ("range-sigma-per-metre", defaulted(&c.range_sigma_per_metre), "added range noise growth per metre")
      ("odom-translation-sigma", defaulted(&odo.translation_sigma), "odometry: m per sqrt(m) of distance error")
      ("odom-heading-sigma", defaulted(&odo.heading_sigma_per_metre),
       "odometry: rad per sqrt(m) of heading random walk")
      ("odom-rotation-sigma", defaulted(&odo.rotation_sigma), "odometry: rad per sqrt(rad) turned")
      ("odom-translation-scale", defaulted(&odo.translation_scale), "odometry: distance scale error")
      ("odom-rotation-scale", defaulted(&odo.rotation_scale), "odometry: rotation scale error")
      ("odom-curvature-bias", defaulted(&odo.curvature_bias), "odometry: rad of heading per metre driven");
  // clang-format on
  po::variables_map vm;
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (!parse("echoloc import carmen --in FILE --out LOG [--ring NAME] [options]", desc, rest, vm, ctx)) return 0;
  if (every < 1 || offset < 0) throw UsageError("--every must be at least 1 and --offset at least 0");
  if (odometry != "default" && odometry != "perfect")
    throw UsageError("--odometry must be default or perfect, not '" + odometry + "'");
  if (odometry == "perfect") odo = OdometryConfig::perfect();
  c.plane_beta = plane * deg;
  c.corner_beta = corner * deg;
  c.edge_beta = edge * deg;
  c.cylinder_beta = cylinder * deg;
  c.clutter_beta = clutter * deg;
  c.view_beta = view * deg;
  c.validate();
  const std::string in = required(vm, "in"), out = required(vm, "out");
  const std::vector<Pose2> ring = ring_by_name(ring_name);
  const CarmenLog carmen = read_carmen(in);
  if (std::size_t(offset) >= carmen.scans.size())
    throw UsageError("--offset " + std::to_string(offset) + " is beyond the log's " +
                     std::to_string(carmen.scans.size()) + " scans");
  PseudoSonarCounts counts;
  const SonarLog log = pseudo_sonar_log(carmen, ring, c, odo, seed, every, offset, &counts);
  write_log(log, out);
  ctx.out << figures(log, counts, out).dump() << "\n";
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

}  // namespace echoloc
