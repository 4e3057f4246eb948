// echoloc track: a whole log relocated, one JSON line per frame (../FORMATS.md, Track), and
// echoloc evaluate --track: the tracked drive scored against the log's truth, and with --method
// mcl|both Monte Carlo localization over the same drive by the same yardstick.
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/config_file.h"
#include "cli/defaults.h"
#include "cli/mcl_options.h"
#include "cli/options.h"
#include "cli/progress.h"
#include "evaluation/mcl_track.h"
#include "evaluation/track_score.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"
#include "maps/json_support.h"
#include "pipeline/track.h"
#include "report/track_svg.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

// The tracker's options, degrees on the command line.
class TrackOptions {
 public:
  po::options_description describe() {
    po::options_description d("Tracking options (docs/track.md)");
    // clang-format off
    d.add_options()
        ("frames", po::value<std::string>(), "A:B: track frames A..B only (default: the whole log)")
        ("seed-window", po::value(&c_.window)->default_value(c_.window), "frames of the segments whose relocation seeds hypotheses")
        ("lock-margin", po::value(&c_.lock_margin)->default_value(c_.lock_margin), "nats: the best hypothesis must lead every rival by this to lock");
    // clang-format on
    return d;
  }
  TrackConfig config() const { return c_; }

 private:
  TrackConfig c_;
};

// The map and the log, read once, and the frames to track.
struct Drive {
  FeatureMap map;
  SonarLog log;
  FrameRange frames;
};

Drive read_drive(const po::variables_map& vm) {
  Drive d;
  const std::string log_path = required(vm, "log");
  d.map = read_map(required(vm, "map"));
  d.log = read_log(log_path);
  if (d.log.frames.empty()) throw InputError(log_path + ": the log has no frames");
  d.frames = frames_of(vm, d.log);
  return d;
}

// A drive tracked (by the tracker or MCL) and its CPU time.
struct Tracked {
  TrackResult result;
  double cpu_ms = 0;
};

double cpu_ms_since(std::clock_t c0) { return 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; }

Tracked run_track(const Drive& d, const po::variables_map& vm, const RelocationOptions& ro, const TrackOptions& to,
                  Context& ctx, const std::string& label) {
  const RelocationConfig rc = ro.config(vm, d.log);
  const SegmentRelocator relocator(d.map, rc, ro.segment());
  TrackConfig tc = to.config();
  tc.beam.use(rc.sensor, vm.count("sensor-model") > 0);  // the tracker hears the relocator's sonar
  Progress progress(ctx.err, label, verbosity(vm), is_terminal(ctx.err));
  const int first = d.frames.first;
  const std::clock_t c0 = std::clock();
  Tracked t;
  t.result = track(relocator, d.log, first, d.frames.last, tc, [&](int done, int total) {
    progress.step(done, total, "frame " + std::to_string(first + done - 1));
  });
  t.cpu_ms = cpu_ms_since(c0);
  progress.finish();
  return t;
}

// MCL over the same frames, read as a tracked drive (evaluation/mcl_track.h).
Tracked run_mcl_track(const Drive& d, const po::variables_map& vm, const MclOptions& mo) {
  const std::clock_t c0 = std::clock();
  const MonteCarloLocalizer mcl(d.map, mo.config(vm, d.log));
  Tracked t;
  t.result = track_with_mcl(mcl, d.log, d.frames.first, d.frames.last);
  t.cpu_ms = cpu_ms_since(c0);
  return t;
}

TrackScore scored(const Tracked& t, const Drive& d, const po::variables_map& vm) {
  try {
    return score_track(t.result, d.log, t.cpu_ms);
  } catch (const InputError& e) {
    throw InputError(required(vm, "log") + ": " + e.what());
  }
}

nlohmann::json frame_json(const TrackFrame& f) {
  nlohmann::json j = {{"frame", f.frame}, {"t", f.t}, {"status", to_string(f.status)}};
  if (f.pose) {
    j["x"] = f.pose->x;
    j["y"] = f.pose->y;
    j["theta"] = f.pose->theta;
  }
  if (f.sigma) j["sigma"] = {f.sigma->x(), f.sigma->y(), f.sigma->z()};
  j["hypotheses"] = f.hypotheses;
  return j;
}

}  // namespace

int track_command(const std::vector<std::string>& args, Context& ctx) {
  RelocationOptions ro;
  TrackOptions to;
  po::options_description desc("echoloc track");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map (echoloc-map/1)")
      ("log", po::value<std::string>(), "sonar log (echoloc-log/1)")
      ("out", po::value<std::string>()->default_value("-"), "JSON Lines output file, - for stdout")
      ("svg", po::value<std::string>(), "also draw the tracked drive over the map into this SVG file");
  // clang-format on
  desc.add(to.describe());
  desc.add(progress_options());
  desc.add(ro.describe());
  desc.add(config_option({"relocation"}));
  po::variables_map vm;
  if (!parse("echoloc track --map M --log L [--out F] [options]", desc, args, vm, ctx)) return 0;
  const std::string out_path = vm["out"].as<std::string>();
  const Drive d = read_drive(vm);
  const Tracked t = run_track(d, vm, ro, to, ctx, "track");
  std::ofstream file;
  if (out_path != "-") {
    file.open(out_path + ".part");
    if (!file) throw InputError(out_path + ": cannot open for writing");
  }
  std::ostream& out = out_path == "-" ? ctx.out : file;
  for (const TrackFrame& f : t.result.frames) out << frame_json(f).dump() << "\n";
  out.flush();
  if (!out) throw InputError(out_path + ": write failed");
  if (out_path != "-") {
    file.close();
    if (std::rename((out_path + ".part").c_str(), out_path.c_str()) != 0) throw InputError(out_path + ": cannot write");
  }
  if (vm.count("svg")) json_support::write_file(vm["svg"].as<std::string>(), track_svg(d.map, d.log, t.result));
  return 0;
}

int evaluate_track(const std::vector<std::string>& args, Context& ctx) {
  RelocationOptions ro;
  TrackOptions to;
  MclOptions mo;
  po::options_description desc("echoloc evaluate --track");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map (echoloc-map/1)")
      ("log", po::value<std::string>(), "sonar log with truth (echoloc-log/1)")
      ("track", po::bool_switch(), "score a tracked drive (echoloc track) instead of segments")
      ("json", po::bool_switch(), "print the figures as JSON instead of a table")
      ("method", defaulted(std::string("search")),
       "search (the tracker, seeded by Algorithm 1), mcl (Monte Carlo localization over the whole drive) or both");
  // clang-format on
  desc.add(to.describe());
  desc.add(progress_options());
  desc.add(ro.describe());
  desc.add(mo.describe());
  desc.add(config_option({"relocation", "mcl"}));
  po::variables_map vm;
  if (!parse("echoloc evaluate --track --map M --log L [--frames A:B] [--json] [--method search|mcl|both] [options]",
             desc, args, vm, ctx))
    return 0;
  const std::string method = method_of(vm);
  const std::string title = required(vm, "map") + " / " + required(vm, "log");
  const Drive d = read_drive(vm);
  std::optional<TrackScore> tracker, filter;
  if (method != "mcl") tracker = scored(run_track(d, vm, ro, to, ctx, "evaluate --track"), d, vm);
  if (method != "search") filter = scored(run_mcl_track(d, vm, mo), d, vm);
  if (vm["json"].as<bool>()) {
    const auto labelled = [&](const TrackScore& s, const char* name) {
      nlohmann::json j = track_json(s);
      j["method"] = name;
      return j;
    };
    nlohmann::json j = method == "both" ? nlohmann::json{{"method", "both"},
                                                         {"track", labelled(*tracker, "track")},
                                                         {"mcl", labelled(*filter, "mcl")}}
                                        : labelled(tracker ? *tracker : *filter, tracker ? "track" : "mcl");
    if (method == "both")
      j["cpu_ratio"] = tracker->cpu_ms > 0 ? nlohmann::json(filter->cpu_ms / tracker->cpu_ms) : nlohmann::json(nullptr);
    j["map"] = required(vm, "map");
    j["log"] = required(vm, "log");
    ctx.out << j.dump() << "\n";
  } else {
    if (tracker) ctx.out << track_table(title + "  (whole drive, tracked)", *tracker);
    if (tracker && filter) ctx.out << "\n";
    if (filter) ctx.out << track_table(title + "  (whole drive, Monte Carlo localization)", *filter);
    if (tracker && filter && tracker->cpu_ms > 0)
      ctx.out << "MCL / tracker CPU: " << std::setprecision(3) << filter->cpu_ms / tracker->cpu_ms << "x\n";
  }
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

}  // namespace echoloc
