// `echoloc calibrate`: the sonar's model fitted from a log with truth (relocation/calibrate.h),
// printed as a table per target type and written as an echoloc-sensor/1 file.
#include <cstdio>
#include <sstream>

#include <boost/program_options.hpp>

#include "cli/command.h"
#include "cli/options.h"
#include "data/sensor_file.h"
#include "data/sonar_log.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"
#include "relocation/calibrate.h"

namespace echoloc {
namespace po = boost::program_options;

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::array<bool, 4> parse_types(const std::string& text) {
  std::array<bool, 4> fit{};
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    bool known = false;
    for (int t = 0; t < 4; ++t)
      if (name == to_string(static_cast<TargetType>(t))) fit[t] = known = true;
    if (!known) throw UsageError("--types: unknown target type '" + name + "' (plane, corner, edge, cylinder)");
  }
  return fit;
}

}  // namespace

int calibrate_command(const std::vector<std::string>& args, Context& ctx) {
  CalibrationConfig c;
  std::string types = "plane,corner,edge,cylinder";
  po::options_description desc("echoloc calibrate");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map (echoloc-map/1)")
      ("log", po::value<std::string>(), "sonar log with truth (echoloc-log/1)")
      ("out", po::value<std::string>(), "output sensor model (echoloc-sensor/1)")
      ("frames", po::value<std::string>(), "A:B: calibrate on frames A..B only (default: all)")
      ("types", po::value(&types)->default_value(types), "target types to fit, comma-separated; the others keep the default model")
      ("min-returns", po::value(&c.min_returns)->default_value(c.min_returns), "fewest matched returns to fit a type")
      ("min-range", po::value<double>(), "metres; default: the log's min_range")
      ("max-range", po::value<double>(), "metres; default: the log's max_range");
  // clang-format on
  po::variables_map vm;
  if (!parse("echoloc calibrate --map M --log L --out SENSOR.json [options]", desc, args, vm, ctx)) return 0;
  const std::string map_path = required(vm, "map"), log_path = required(vm, "log"), out = required(vm, "out");
  c.fit = parse_types(types);
  const FeatureMap map = read_map(map_path);
  SonarLog log = read_log(log_path);
  if (vm.count("frames")) {
    const FrameRange r = parse_frames(vm["frames"].as<std::string>());
    if (r.last >= static_cast<int>(log.frames.size()))
      throw InputError(log_path + ": frames " + std::to_string(r.first) + ":" + std::to_string(r.last) +
                       " beyond the log's " + std::to_string(log.frames.size()) + " frames");
    log.frames = std::vector<Frame>(log.frames.begin() + r.first, log.frames.begin() + r.last + 1);
  }
  c.min_range = vm.count("min-range") ? vm["min-range"].as<double>() : log.min_range;
  c.max_range = vm.count("max-range") ? vm["max-range"].as<double>() : log.max_range;
  Calibration cal;
  try {
    cal = calibrate(make_scene(map), log, c);
  } catch (const InputError& e) {
    throw InputError(log_path + ": " + e.what());
  }
  SensorFileInfo info;
  info.source = log_path;
  ctx.out << "calibrated on " << cal.frames << " frames with truth: " << cal.returns << " returns, " << cal.matched
          << " matched at their true poses\n";
  ctx.out << "type       returns  events  cone_deg  detection  rms_m\n";
  for (int t = 0; t < 4; ++t) {
    const TypeCalibration& tc = cal.types[t];
    info.returns[t] = tc.fitted ? tc.returns : -1;
    std::string name = to_string(static_cast<TargetType>(t));
    name.resize(10, ' ');
    ctx.out << name << " " << std::string(7 - std::min<std::size_t>(7, std::to_string(tc.returns).size()), ' ')
            << tc.returns << " " << std::string(7 - std::min<std::size_t>(7, std::to_string(tc.events).size()), ' ')
            << tc.events << "  " << fixed(tc.cone / SensorModel::kDeg, 1) << (tc.fitted ? "     " : "*    ")
            << fixed(tc.detection, 3) << "      " << fixed(tc.spread, 3) << "\n";
  }
  ctx.out << "range noise: sigma = " << fixed(cal.model.sigma0, 4) << " m + " << fixed(cal.model.sigma_per_metre, 4)
          << " x range (" << cal.residuals << " residuals); outliers " << fixed(100.0 * cal.model.outlier_rate, 1)
          << " %\n";
  bool any_prior = false;
  for (const TypeCalibration& tc : cal.types) any_prior = any_prior || !tc.fitted;
  if (any_prior) ctx.out << "* not fitted (not asked for, or not in the map): the default model's\n";
  write_sensor_model(cal.model, out, info);
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

}  // namespace echoloc
