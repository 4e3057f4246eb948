// echoloc map extract: a feature map (echoloc-map/1) from laser scans at known poses (a CARMEN
// log, plain or .gz), or from the returns of a sonar log with truth; prints the fit figures as
// one JSON line and optionally draws the map over the points (SVG).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/defaults.h"
#include "data/carmen.h"
#include "data/laser_points.h"
#include "data/sonar_log.h"
#include "maps/extract.h"
#include "maps/grid_extract.h"
#include "report/map_svg.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

struct Selection {
  int every = 1, offset = 0, last = -1;  // last -1: to the end
  bool takes(std::size_t k) const {
    return k >= std::size_t(offset) && (last < 0 || k <= std::size_t(last)) && (k - offset) % every == 0;
  }
};

// Each laser scan: its points in the map frame, seen from the laser (data/laser_points.h).
std::vector<ScanPoints> carmen_scans(const CarmenLog& log, double min_range, double max_range, Selection sel) {
  std::vector<ScanPoints> out;
  for (std::size_t k = 0; k < log.scans.size(); ++k)
    if (sel.takes(k)) out.push_back(laser_points(log.scans[k], log.scans[k].pose, min_range, max_range));
  return out;
}

// A sonar log's returns as points on the sensor axes (truth pose, sensor pose, range); each
// sensor's returns over `track` consecutive frames form one scan (a sonar sweeping a wall as
// the robot drives), seen from where the sensor was.
std::vector<ScanPoints> sonar_scans(const SonarLog& log, const std::string& path, int track, Selection sel) {
  std::vector<ScanPoints> out;
  for (std::size_t i = 0; i < log.sensors.size(); ++i) {
    for (std::size_t start = 0; start < log.frames.size(); start += track) {
      ScanPoints s;
      bool gap = false;
      for (std::size_t k = start; k < std::min(log.frames.size(), start + track); ++k) {
        const Frame& f = log.frames[k];
        if (!sel.takes(k)) continue;
        if (!f.truth) throw InputError(path + ": frame " + std::to_string(k) + " has no truth to place its returns");
        const std::optional<double>& r = f.ranges[i];
        if (!r) {
          gap = true;
          continue;
        }
        const Pose2 sensor = f.truth->compose(log.sensors[i]);
        s.origins.push_back(sensor.translation());
        s.points.push_back(sensor.transform({*r, 0.0}));
        s.after_gap.push_back(gap);
        gap = false;
      }
      if (!s.points.empty()) out.push_back(std::move(s));
    }
  }
  return out;
}

// The map's features counted by type into j: "planes", "corners", "edges", "cylinders".
void count_types(const FeatureMap& map, nlohmann::ordered_json& j) {
  std::map<std::string, int> types;
  for (const Feature& f : map.features) ++types[to_string(f.target.type)];
  for (const char* t : {"plane", "corner", "edge", "cylinder"}) j[std::string(t) + "s"] = types[t];
}

// Peak resident memory of this process so far (VmHWM), in MB; -1 where /proc is absent.
double peak_mb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1.0;
}

// --grid: a map_server grid scanned by a virtual laser (maps/grid_extract.h).
int grid_extract(const po::variables_map& vm, const std::string& out_path, double dot, GridExtractConfig gc,
                 Context& ctx) {
  const std::string in_path = vm["grid"].as<std::string>();
  const auto started = std::chrono::steady_clock::now();
  const GridRead read = read_grid(in_path);
  GridExtraction ex = extract_grid(read.grid, gc);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  ex.map.name = vm.count("name") ? vm["name"].as<std::string>() : std::filesystem::path(in_path).filename().string();
  if (ex.map.features.empty()) throw InputError(in_path + ": no wall or pillar survived extraction");
  write_map(ex.map, out_path);
  if (vm.count("svg")) {  // the map over the grid's occupied cells
    ScanPoints occupied;
    for (int j = 0; j < read.grid.height; ++j)
      for (int i = 0; i < read.grid.width; ++i)
        if (read.grid.at(i, j) == Cell::Occupied) occupied.points.push_back(read.grid.centre(i, j));
    occupied.origins.push_back(Eigen::Vector2d::Zero());
    const std::string svg_path = vm["svg"].as<std::string>();
    std::ofstream svg(svg_path);
    if (!(svg << map_svg(ex.map, std::span(&occupied, 1), dot)) || !svg.flush())
      throw InputError(svg_path + ": write failed");
  }
  const GridExtractStats& s = ex.stats;
  const GridReport& r = read.report;
  nlohmann::ordered_json j{{"map", out_path},
                           {"grid", {read.grid.width, read.grid.height}},
                           {"resolution", read.grid.resolution},
                           {"cells", {{"free", r.free}, {"occupied", r.occupied}, {"unknown", r.unknown}}},
                           {"occupied_thresh_used", r.occupied_used},
                           {"decision", r.decision},
                           {"speckle_cells", s.speckle_cells},
                           {"scans", s.extract.scans},
                           {"points", s.extract.points},
                           {"walls_merged", s.extract.walls_merged},
                           {"walls_kept", s.extract.walls_kept},
                           {"frontier_edges_dropped", s.frontier_edges},
                           {"features", ex.map.features.size()}};
  count_types(ex.map, j);
  j["boundary_cells"] = s.boundary_cells;
  j["coverage"] = s.coverage();
  j["elapsed_ms"] = ms;
  j["peak_mb"] = peak_mb();
  ctx.out << j.dump() << "\n";
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

// What `map extract` prints: the extraction's counts, by feature type, and how much it explained.
nlohmann::ordered_json figures(const Extraction& ex, const ExtractConfig& c, const std::string& out_path, double ms) {
  const ExtractStats& s = ex.stats;
  nlohmann::ordered_json j{{"map", out_path},
                           {"scans", s.scans},
                           {"points", s.points},
                           {"pieces", s.pieces},
                           {"circles", s.circles},
                           {"walls_merged", s.walls_merged},
                           {"walls_kept", s.walls_kept},
                           {"cylinders_merged", s.cylinders_merged},
                           {"features", ex.map.features.size()}};
  count_types(ex.map, j);
  j["fit_distance"] = c.fit_distance;
  j["explained"] = s.explained_fraction();
  j["elapsed_ms"] = ms;
  return j;
}

}  // namespace

int map_extract(const std::vector<std::string>& args, Context& ctx) {
  ExtractConfig c;
  Selection sel;
  double min_range = 0.05, max_range = 20.0, break_distance = -1.0, dot = 0.1;
  double merge_angle_deg = c.merge_angle / ExtractConfig::kDeg;
  int track = 10;
  GridExtractConfig gc;
  double beam_step_deg = gc.beam_step / GridExtractConfig::kDeg;
  po::options_description desc("echoloc map extract");
  // clang-format off
  desc.add_options()("carmen", po::value<std::string>(), "CARMEN laser log (plain or .gz), poses taken as true")
      ("log", po::value<std::string>(),
       "or: sonar log with truth (echoloc-log/1); returns become points on the sensor axes")
      ("grid", po::value<std::string>(), "or: ROS map_server occupancy grid (YAML beside a PGM or PNG image)")
      ("out", po::value<std::string>(), "output feature map (echoloc-map/1)")
      ("name", po::value<std::string>(), "map name (default: the input file's name)")
      ("svg", po::value<std::string>(), "also draw the map over the points into this SVG file")
      ("svg-dot", defaulted(&dot), "SVG: metres per drawn point (one dot per square)")
      ("every", defaulted(&sel.every), "use every N-th scan (frame) ...")
      ("offset", defaulted(&sel.offset), "... starting at this one")
      ("last", defaulted(&sel.last), "... up to this one (-1: the last; a map of a drive's first half for a later visit)")
      ("min-range", defaulted(&min_range), "metres: laser readings at or below are ignored")
      ("max-range", defaulted(&max_range),
       "metres: laser readings at or beyond are ignored (and at or beyond the log's maximum: no return)")
      ("pose-spacing", defaulted(&gc.pose_spacing), "--grid: metres between the virtual laser's poses")
      ("beam-step-deg", defaulted(&beam_step_deg), "--grid: degrees between the virtual laser's beams")
      ("track", defaulted(&track), "--log: frames per scan of one sensor")
      ("break-distance", po::value(&break_distance), "metres: gap that starts a new cluster (default 0.10; --log: 0.5)")
      ("split-tolerance", defaulted(&c.scan.split_tolerance),
       "metres: split a piece where a point is farther from its chord")
      ("min-points", defaulted(&c.scan.min_points), "fewest points of a piece")
      ("merge-angle-deg", defaulted(&merge_angle_deg), "degrees: collinear pieces differ by less")
      ("merge-distance", defaulted(&c.merge_distance), "metres: ... and lie this close to one line")
      ("merge-gap", defaulted(&c.merge_gap), "metres: ... and leave a gap no wider")
      ("duplicate-distance", defaulted(&c.duplicate_distance), "metres: overlapping parallel walls this close are one")
      ("min-scans", defaulted(&c.min_scans), "walls seen in fewer scans are dropped")
      ("min-wall-length", defaulted(&c.min_wall_length), "metres: shorter walls are dropped")
      ("junction-distance", defaulted(&c.junction_distance), "metres: wall ends this close to a junction are joined")
      ("min-jamb-scans", defaulted(&c.min_jamb_scans),
       "a free wall end is an edge only if this many scans saw a surface end there (0: always)")
      ("min-point-scans", defaulted(&c.min_point_scans),
       "corners and edges seen in this many scans are added where walls do not give them")
      ("min-cylinder-scans", defaulted(&c.min_cylinder_scans), "cylinders seen in fewer scans are dropped")
      ("fit-distance", defaulted(&c.fit_distance), "metres: a point this close to a feature is explained");
  // clang-format on
  po::variables_map vm;
  if (!parse("echoloc map extract (--carmen FILE | --log FILE | --grid MAP.yaml) --out MAP [--svg FILE] [options]",
             desc, args, vm, ctx))
    return 0;
  if (vm.count("carmen") + vm.count("log") + vm.count("grid") != 1)
    throw UsageError("give exactly one of --carmen FILE, --log FILE or --grid MAP.yaml");
  if (sel.every < 1 || sel.offset < 0) throw UsageError("--every must be at least 1 and --offset at least 0");
  if (track < 1) throw UsageError("--track must be at least 1");
  if (!(min_range >= 0.0 && max_range > min_range)) throw UsageError("0 <= --min-range < --max-range required");
  if (!(dot > 0.0)) throw UsageError("--svg-dot must be positive");
  c.merge_angle = merge_angle_deg * ExtractConfig::kDeg;
  const std::string out_path = required(vm, "out");
  if (vm.count("grid")) {
    gc.extract = c;
    gc.beam_step = beam_step_deg * GridExtractConfig::kDeg;
    return grid_extract(vm, out_path, dot, gc, ctx);
  }
  const std::string in_path = vm.count("carmen") ? vm["carmen"].as<std::string>() : vm["log"].as<std::string>();
  c.scan.break_distance = break_distance >= 0.0 ? break_distance : vm.count("log") ? 0.5 : c.scan.break_distance;

  std::vector<ScanPoints> scans;
  if (vm.count("carmen")) {
    scans = carmen_scans(read_carmen(in_path), min_range, max_range, sel);
  } else {
    scans = sonar_scans(read_log(in_path), in_path, track, sel);
  }
  if (scans.empty()) throw UsageError("--offset " + std::to_string(sel.offset) + " leaves no scan");
  const auto started = std::chrono::steady_clock::now();
  Extraction ex = extract_map(scans, c);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  ex.map.name = vm.count("name") ? vm["name"].as<std::string>() : std::filesystem::path(in_path).filename().string();
  if (ex.map.features.empty()) throw InputError(in_path + ": no wall or cylinder survived extraction (too few scans?)");
  write_map(ex.map, out_path);
  if (vm.count("svg")) {
    const std::string svg_path = vm["svg"].as<std::string>();
    std::ofstream svg(svg_path);
    if (!(svg << map_svg(ex.map, scans, dot)) || !svg.flush()) throw InputError(svg_path + ": write failed");
  }

  ctx.out << figures(ex, c, out_path, ms).dump() << "\n";
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

}  // namespace echoloc
