#include "cli/cli.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/config_file.h"
#include "cli/defaults.h"
#include "cli/distribute.h"
#include "cli/mcl_options.h"
#include "cli/options.h"
#include "cli/outcome_codec.h"
#include "cli/progress.h"
#include "evaluation/evaluate.h"
#include "geometry/errors.h"
#include "maps/derive.h"
#include "maps/environments.h"
#include "maps/feature_map.h"
#include "maps/json_support.h"
#include "pipeline/result_json.h"
#include "relocation/align.h"
#include "relocation/relocate.h"
#include "report/report.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

int relocate(const std::vector<std::string>& args, Context& ctx) {
  RelocationOptions ro;
  po::options_description desc("echoloc relocate");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map (echoloc-map/1)")
      ("log", po::value<std::string>(), "sonar log (echoloc-log/1)")
      ("frame", po::value<int>(), "relocate from the single scan of frame K")
      ("frames", po::value<std::string>(), "A:B: relocate from frames A..B with their odometry (pose at B)");
  // clang-format on
  desc.add(ro.describe());
  desc.add(config_option({"relocation"}));
  po::variables_map vm;
  if (!parse("echoloc relocate --map M --log L (--frame K | --frames A:B) [options]", desc, args, vm, ctx)) return 0;
  if (vm.count("frame") == vm.count("frames")) throw UsageError("give exactly one of --frame K or --frames A:B");
  const FeatureMap map = read_map(required(vm, "map"));
  const SonarLog log = read_log(required(vm, "log"));
  const FrameRange range = vm.count("frame") ? FrameRange{vm["frame"].as<int>(), vm["frame"].as<int>()}
                                             : parse_frames(vm["frames"].as<std::string>());
  if (range.first < 0) throw UsageError("--frame must be zero or more");
  const SegmentRelocator relocator(map, ro.config(vm, log), ro.segment());
  const std::vector<Observation> obs = observations(log, range.first, range.last);
  const auto started = Clock::now();
  const RelocationResult result = relocator.relocate(obs);
  ctx.out << result_json(range.first, range.last, result, ms_since(started), map, obs).dump() << "\n";
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

int align_maps(const std::vector<std::string>& args, Context& ctx) {
  AlignConfig ac;
  int pair_features = -1;
  po::options_description desc("echoloc align");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "global feature map M")
      ("local", po::value<std::string>(), "local feature map N, in its own frame")
      ("position-tolerance", defaulted(&ac.position_tolerance), "metres: features match this close")
      ("min-matches", defaulted(&ac.min_matches), "N: fewest matched features")
      ("delta", defaulted(&ac.delta), "Delta: keep solutions within Delta matches of the best")
      ("max-solutions", defaulted(&ac.max_solutions), "return at most this many solutions")
      ("deadline-ms", defaulted(&ac.deadline_ms), "stop after this many ms (0: none)")
      ("fit-grid", po::value<std::string>(), "with --fit-carmen: refine the best pose by a dense fit of the log's laser points to this grid's occupied cells (the local map extracted from it)")
      ("fit-carmen", po::value<std::string>(), "CARMEN log whose laser points (at their poses, the global map's frame) the grid is fitted to")
      ("fit-every", po::value<int>()->default_value(5), "use every K-th scan of --fit-carmen")
      ("pair-features", po::value(&pair_features)->default_value(-1), "M: only pairs among the M most distinctive local features generate hypotheses (0: all; -1: all up to 100 local features, else 30)");
  // clang-format on
  po::variables_map vm;
  if (!parse("echoloc align --map M --local N [options]", desc, args, vm, ctx)) return 0;
  const FeatureMap global = read_map(required(vm, "map"));
  const FeatureMap local = read_map(required(vm, "local"));
  // Building scale (docs/grids.md): 30 distinctive features find two such maps' alignment in
  // under a second, where every pair of 860 takes many minutes.
  ac.pair_features = pair_features >= 0 ? pair_features : local.features.size() > 100 ? 30 : 0;
  const auto started = Clock::now();
  const RelocationResult result = align(global, local, ac);
  nlohmann::json j = result_json(0, 0, result, ms_since(started), global, {});
  j.erase("first");
  j.erase("last");
  if (vm.count("fit-grid") != vm.count("fit-carmen")) throw UsageError("--fit-grid and --fit-carmen go together");
  if (vm.count("fit-grid") && !result.solutions.empty())  // the reference: a dense fit of the log's points
    j["dense_fit"] = dense_fit(vm["fit-grid"].as<std::string>(), vm["fit-carmen"].as<std::string>(),
                               std::max(1, vm["fit-every"].as<int>()), result.solutions.front().pose);
  ctx.out << j.dump() << "\n";
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

int map_command(const std::vector<std::string>& args, Context& ctx) {
  if (args.empty())
    throw UsageError("missing map subcommand (derive, make, extract, rasterize or move; try echoloc map --help)");
  if (args[0] == "--help" || args[0] == "-h") {
    ctx.out << "usage: echoloc map derive --map IN --out OUT\n"
               "       echoloc map extract (--carmen FILE | --log FILE) --out MAP [options]\n"
               "       echoloc map extract --grid MAP.yaml --out MAP [--svg F]\n"
               "       echoloc map rasterize --map MAP --resolution R --out OUT.yaml\n"
               "       echoloc map move --map MAP --pose X,Y,THETA [--scale S] --out OUT\n"
               "       echoloc map make --env NAME --out OUT\n\n"
               "  derive   add the corners and edges where the map's walls meet\n"
               "  extract  build a map from laser scans at known poses (a CARMEN log), a sonar log with truth\n"
               "           or a ROS map_server occupancy grid\n"
               "  rasterize  write a map_server occupancy grid (YAML + PGM) of a feature map\n"
               "  move     place a map (and its free space) in another frame: a pose, and a scale applied first\n"
               "  make     write one of the shipped environments (";
    for (const std::string& n : environment_names()) ctx.out << (n == environment_names().front() ? "" : ", ") << n;
    ctx.out << ")\n";
    return 0;
  }
  po::options_description desc("echoloc map " + args[0]);
  po::variables_map vm;
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "derive") {
    desc.add_options()("map", po::value<std::string>(), "input feature map")("out", po::value<std::string>(),
                                                                             "output feature map");
    if (!parse("echoloc map derive --map IN --out OUT", desc, rest, vm, ctx)) return 0;
    const FeatureMap map = read_map(required(vm, "map"));
    write_map(derive_corners_and_edges(map), required(vm, "out"));
    return 0;
  }
  if (args[0] == "make") {
    desc.add_options()("env", po::value<std::string>(), "environment name")("out", po::value<std::string>(),
                                                                            "output feature map");
    if (!parse("echoloc map make --env NAME --out OUT", desc, rest, vm, ctx)) return 0;
    const std::string out = required(vm, "out");
    write_map(make_environment(required(vm, "env")).map, out);
    return 0;
  }
  if (args[0] == "extract") return map_extract(std::vector<std::string>(args.begin() + 1, args.end()), ctx);
  if (args[0] == "rasterize") return map_rasterize(rest, ctx);
  if (args[0] == "move") return map_move(rest, ctx);
  throw UsageError("unknown map subcommand '" + args[0] + "' (expected derive, make, extract, rasterize or move)");
}

// What `evaluate` prints: the summary as a table or, with --json, as one object.
void print_evaluation(std::ostream& out, const std::vector<SegmentOutcome>& outcomes, const EvaluationConfig& ec,
                      const std::string& map_path, const std::string& log_path, double index_ms, bool json) {
  const EvaluationSummary summary = summarize(outcomes);
  if (json) {
    nlohmann::json j = summary_json(summary, outcomes);
    j["map"] = map_path;
    j["log"] = log_path;
    j["window"] = ec.window;
    j["stride"] = ec.stride;
    j["index_build_ms"] = index_ms;
    out << j.dump() << "\n";
  } else {
    out << summary_table(map_path + " / " + log_path + "  (window " + std::to_string(ec.window) + ", stride " +
                             std::to_string(ec.stride) + ")",
                         summary)
        << index_line(index_ms);
  }
}

int evaluate_command(const std::vector<std::string>& args, Context& ctx) {
  if (std::find(args.begin(), args.end(), "--track") != args.end()) return evaluate_track(args, ctx);
  RelocationOptions ro;
  EvaluationConfig ec;
  double success_theta_deg = ec.success_theta * 180.0 / std::numbers::pi;
  po::options_description desc("echoloc evaluate");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map (echoloc-map/1)")
      ("log", po::value<std::string>(), "sonar log with truth (echoloc-log/1)")
      ("window", defaulted(&ec.window), "W: frames per segment (1: single scans)")
      ("stride", defaulted(&ec.stride), "S: frames between segment ends")
      ("frames", po::value<std::string>(), "A:B: the segments within frames A..B only (default: the whole log)")
      ("success-xy", defaulted(&ec.success_xy), "metres: a solution this close is correct")
      ("success-theta-deg", defaulted(&success_theta_deg), "degrees: ... and this close in heading")
      ("json", po::bool_switch(), "print the figures as JSON instead of a table")
      ("method", defaulted(std::string("search")),
       "search (Algorithm 1), mcl (Monte Carlo localization, the baseline) or both side by side")
      ("html", po::value<std::string>(),
       "also write a self-contained HTML report (tables, plots, pictures of failures) to this file");
  // clang-format on
  desc.add(progress_options());
  desc.add(ro.describe());
  MclOptions mo;
  desc.add(mo.describe());
  desc.add(config_option({"relocation", "mcl"}));
  po::variables_map vm;
  if (!parse("echoloc evaluate --map M --log L [--window W] [--stride S] [--frames A:B] [--json] [--method search|mcl|both] "
             "[options]",
             desc, args, vm, ctx))
    return 0;
  const std::string method = method_of(vm);
  if (vm.count("html") && method != "search") throw UsageError("--html reports --method search only");
  if (ec.window < 1 || ec.stride < 1) throw UsageError("--window and --stride must be at least 1");
  if (!(ec.success_xy > 0.0) || !(success_theta_deg > 0.0))
    throw UsageError("--success-xy and --success-theta-deg must be positive");
  ec.success_theta = success_theta_deg * std::numbers::pi / 180.0;
  if (method != "search" && !output_rank()) return 0;  // the baseline runs in one process (rank 0)
  const std::string map_path = required(vm, "map"), log_path = required(vm, "log");
  const FeatureMap map = read_map(map_path);
  const SonarLog log = read_log(log_path);
  const FrameRange range = frames_of(vm, log);
  ec.first = range.first, ec.last = range.last;
  if (vm.count("frames") && ec.window > range.last - range.first + 1)
    throw UsageError("--window " + std::to_string(ec.window) + " exceeds the " +
                     std::to_string(range.last - range.first + 1) + " frames evaluated");
  const SegmentRelocator relocator(map, ro.config(vm, log), ro.segment());
  if (method != "search")
    return evaluate_baseline(method, mo.config(vm, log), relocator, map, log, ec, map_path, log_path,
                             vm["json"].as<bool>(), ctx);
  const double index_ms = prepare_search(relocator);
  std::vector<SegmentOutcome> outcomes;
  Progress progress(ctx.err, "evaluate", verbosity(vm), is_terminal(ctx.err));
  const auto report = [&](const SegmentOutcome& o, int done, int total) {
    progress.step(done, total,
                  "frames " + std::to_string(o.first) + ".." + std::to_string(o.last) + ": " +
                      std::to_string(o.solutions) + " solutions, correct rank " + std::to_string(o.correct_rank) +
                      ", " + std::to_string(std::lround(o.elapsed_ms)) + " ms");
  };
  // Segment by segment, spread over the ranks of an MPI job if there is one (cli/distribute.h).
  const std::vector<SegmentSpan> spans = evaluation_spans(log, ec);
  const SegmentMethod search = search_method(relocator, log);
  try {
    distribute(
        static_cast<int>(spans.size()),
        [&](int i) { return encode_outcome(evaluate_segment(search, log, ec, spans[i])); },
        [&](int, std::string&& bytes) {
          outcomes.push_back(decode_outcome(bytes));
          report(outcomes.back(), static_cast<int>(outcomes.size()), static_cast<int>(spans.size()));
        });
  } catch (const InputError& e) {
    throw InputError(log_path + ": " + e.what());
  }
  if (!output_rank()) return 0;
  progress.finish();
  if (vm.count("html")) {
    ReportConfig rc;
    rc.details = {{"map", map_path},
                  {"log", log_path},
                  {"window, stride", std::to_string(ec.window) + ", " + std::to_string(ec.stride)},
                  {"frames", std::to_string(range.first) + ".." + std::to_string(range.last)}};
    rc.evaluation = ec;
    rc.render.beta = relocator.relocator().config().sensor.cone(TargetType::Plane);
    json_support::write_file(vm["html"].as<std::string>(), html_report(map, log, outcomes, rc));
  }
  print_evaluation(ctx.out, outcomes, ec, map_path, log_path, index_ms, vm["json"].as<bool>());
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

const std::map<std::string, std::pair<int (*)(const std::vector<std::string>&, Context&), const char*>>& commands() {
  static const std::map<std::string, std::pair<int (*)(const std::vector<std::string>&, Context&), const char*>> c{
      {"relocate", {relocate, "relocate from one scan (--frame K) or a segment (--frames A:B)"}},
      {"batch", {batch, "relocate every segment of a log, one JSON line each"}},
      {"align", {align_maps, "place a local feature map in a global one"}},
      {"local-map", {local_map, "fuse the returns of frames A..B into a local feature map"}},
      {"map", {map_command, "map tools: derive corners and edges from walls, make a shipped environment"}},
      {"evaluate", {evaluate_command, "relocate every segment of a log and score against its truth"}},
      {"simulate", {simulate, "simulate sonar scans at given or random poses in a map"}},
      {"calibrate", {calibrate_command, "fit the sonar's model (cones, detection, noise) from a log with truth"}},
      {"import", {import_command, "import carmen: a pseudo-sonar log from a CARMEN laser log"}},
      {"render", {render, "draw a relocation as SVG: map, sonar returns, solutions, truth"}},
      {"track", {track_command, "relocate a whole log: every frame's pose and how sure it is"}},
      {"config", {config_command, "print every tuning option at its default as a config file (--defaults)"}},
  };
  return c;
}

void overview(std::ostream& out) {
  out << "usage: echoloc <command> [options]   (echoloc <command> --help for details)\n\ncommands:\n";
  for (const auto& [name, entry] : commands())
    out << "  " << name << std::string(10 - name.size(), ' ') << entry.second << "\n";
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  Context ctx{out, err};
  try {
    if (argc < 2) throw UsageError("missing command (try echoloc --help)");
    const std::string name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
      overview(out);
      return 0;
    }
    const auto it = commands().find(name);
    if (it == commands().end()) throw UsageError("unknown command '" + name + "' (try echoloc --help)");
    return it->second.first(std::vector<std::string>(argv + 2, argv + argc), ctx);
  } catch (const UsageError& e) {
    err << "echoloc: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const po::error& e) {
    err << "echoloc: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const ConfigError& e) {
    err << "echoloc: bad option: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    err << "echoloc: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    err << "echoloc: " << one_line(e.what()) << "\n";
    return 1;
  }
}

}  // namespace echoloc
