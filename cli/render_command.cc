// echoloc render: one relocation as an SVG picture (report/render.h). The solutions come from
// a result file (--result, as relocate prints it) or, given a log and no result, from running
// the relocation on the frames asked for as `relocate` does, so one command shows everything.
// A local map drawn over the global one comes from a file (--local) or is fused from the
// segment's own returns (--local-map, local_mapping/local_map.h).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "cli/command.h"
#include "cli/config_file.h"
#include "cli/defaults.h"
#include "cli/options.h"
#include "local_mapping/local_map.h"
#include "maps/json_support.h"
#include "pipeline/result_json.h"
#include "pipeline/segment_relocation.h"
#include "report/render.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

// The options of `render` besides the relocation's, bound to rc where they set it.
po::options_description render_options(RenderConfig& rc) {
  po::options_description desc("echoloc render");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map (echoloc-map/1)")
      ("log", po::value<std::string>(), "sonar log: draws the returns, and the truth where the log has it")
      ("frame", po::value<int>(), "the single scan of frame K")
      ("frames", po::value<std::string>(), "A:B: the segment of frames A..B (returns carried to B by odometry)")
      ("result", po::value<std::string>(), "a result as relocate prints it (default with --log: relocate now)")
      ("local", po::value<std::string>(), "a local feature map (its own frame) drawn over the map")
      ("local-map", po::bool_switch(), "or: draw the local map fused from the segment's returns")
      ("local-pose", po::value<std::string>(),
       "X,Y,THETA (metres, radians): where the local map's origin lies; default: the solution the returns hang from")
      ("at", defaulted(&rc.returns_at), "rank of the solution the returns (and local map) hang from; 0: the truth")
      ("view", po::value<std::string>(), "X0,Y0,X1,Y1: the part of the map drawn, metres (default: all of it)")
      ("width", defaulted(&rc.width), "picture width in pixels")
      ("max-drawn", defaulted(&rc.max_solutions), "draw at most this many solutions")
      ("title", po::value(&rc.title), "a line of text above the picture")
      ("out", po::value<std::string>(), "output SVG file, - for stdout");
  // clang-format on
  return desc;
}

// The frames asked for (--frame K, --frames A:B) or those the result names, which must agree.
std::optional<FrameRange> frames_to_draw(const po::variables_map& vm, const std::optional<ResultRecord>& record) {
  std::optional<FrameRange> range;
  if (vm.count("frame")) range = FrameRange{vm["frame"].as<int>(), vm["frame"].as<int>()};
  if (vm.count("frames")) range = parse_frames(vm["frames"].as<std::string>());
  if (range && range->first < 0) throw UsageError("--frame must be zero or more");
  if (record && record->first >= 0) {
    const FrameRange used{record->first, record->last};
    if (range && (range->first != used.first || range->last != used.last))
      throw UsageError("the result is for frames " + std::to_string(used.first) + ":" + std::to_string(used.last) +
                       ", not the frames asked for");
    range = used;
  }
  return range;
}

// --view X0,Y0,X1,Y1 as a box.
Eigen::AlignedBox2d view_box(const std::string& text) {
  const std::vector<double> v = numbers(text, 4, "view");
  if (!(v[0] < v[2] && v[1] < v[3])) throw UsageError("--view needs X0 < X1 and Y0 < Y1");
  return Eigen::AlignedBox2d(Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3]));
}

// Where the local map's origin is drawn: --local-pose, else the pose the returns hang from.
Pose2 local_map_pose(const po::variables_map& vm, const RenderInput& in, const RenderConfig& rc) {
  if (vm.count("local-pose")) {
    const std::vector<double> p = numbers(vm["local-pose"].as<std::string>(), 3, "local-pose");
    return {p[0], p[1], p[2]};
  }
  if (const std::optional<Pose2> at = returns_pose(in, rc)) return *at;
  throw UsageError("--local needs --local-pose, or a solution or truth to place it at");
}

}  // namespace

int render(const std::vector<std::string>& args, Context& ctx) {
  RelocationOptions ro;
  RenderConfig rc;
  po::options_description desc = render_options(rc);
  desc.add(ro.describe());
  desc.add(config_option({"relocation"}));
  po::variables_map vm;
  if (!parse(
          "echoloc render --map M [--log L (--frame K | --frames A:B)] [--result R] [--local N] --out F.svg [options]",
          desc, args, vm, ctx))
    return 0;
  if (vm.count("frame") && vm.count("frames")) throw UsageError("give at most one of --frame K or --frames A:B");
  const bool fused = vm["local-map"].as<bool>();
  if (fused && (vm.count("local") || !vm.count("log"))) throw UsageError("--local-map needs --log, and not --local");
  if (vm.count("view")) rc.view = view_box(vm["view"].as<std::string>());
  const std::string out_path = required(vm, "out");
  const std::string map_path = required(vm, "map");
  const FeatureMap map = read_map(map_path);

  std::optional<ResultRecord> record;
  if (vm.count("result")) record = read_result(vm["result"].as<std::string>());
  const std::optional<FrameRange> range = frames_to_draw(vm, record);

  RenderInput in;
  in.map = &map;
  FeatureMap local;
  std::vector<Observation> obs;
  RelocationResult result;
  if (vm.count("log")) {
    const std::string log_path = vm["log"].as<std::string>();
    const SonarLog log = read_log(log_path);
    if (!range) throw UsageError("with --log, give --frame K or --frames A:B (or a --result that names its frames)");
    try {
      obs = observations(log, range->first, range->last);
    } catch (const InputError& e) {
      throw InputError(log_path + ": " + e.what());
    }
    in.truth = log.frames[range->last].truth;
    const RelocationConfig config = ro.config(vm, log);
    if (!record) result = SegmentRelocator(map, config, ro.segment()).relocate(obs);
    if (fused) {
      LocalMapConfig lc = ro.segment().local_map;  // as segment relocation builds it
      lc.use(config.sensor);
      lc.max_range = std::min(lc.max_range, config.max_range);
      local = build_local_map(obs, lc).feature_map();  // may be empty: nothing is drawn
    }
  }
  rc.beta = ro.config(vm, SonarLog{}).sensor.cone(TargetType::Plane);
  if (record) result = to_relocation_result(*record, map, obs, vm["result"].as<std::string>());
  in.observations = obs;
  if (record || vm.count("log")) in.result = &result;

  if (vm.count("local")) local = read_map(vm["local"].as<std::string>());
  if (vm.count("local") || fused) {
    in.local_map = &local;
    in.local_pose = local_map_pose(vm, in, rc);
  }
  const std::string svg = render_svg_document(in, rc);
  if (out_path == "-") {
    ctx.out << svg;
    if (!ctx.out.flush()) throw InputError("-: write failed");
  } else {
    json_support::write_file(out_path, svg);
  }
  return 0;
}

}  // namespace echoloc
