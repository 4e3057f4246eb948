// echoloc simulate: sonar logs from a map, at given or random poses (independent scans) or
// along a driven path (odometry with drift), with the ideal or realistic sonar of
// data/simulator.h and optional people as unmapped clutter.
#include <fstream>
#include <numbers>
#include <random>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/defaults.h"
#include "data/rings.h"
#include "data/simulator.h"
#include "data/trajectory.h"
#include "geometry/distances.h"
#include "maps/feature_map.h"
#include "maps/free_space.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
}

// A JSON array of points with `n` finite coordinates each: [[x, y(, theta)], ...].
std::vector<std::vector<double>> read_points(const std::string& path, std::size_t n, const char* what) {
  const nlohmann::json j = read_json(path);
  if (!j.is_array() || j.empty()) throw InputError(path + ": expected a non-empty array of " + what);
  std::vector<std::vector<double>> out;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const auto& p = j[k];
    bool ok = p.is_array() && p.size() == n;
    std::vector<double> v;
    for (std::size_t i = 0; ok && i < n; ++i) {
      ok = p[i].is_number() && std::isfinite(p[i].get<double>());
      if (ok) v.push_back(p[i].get<double>());
    }
    if (!ok) throw InputError(path + ": entry " + std::to_string(k) + ": expected " + what + " of finite numbers");
    out.push_back(std::move(v));
  }
  return out;
}

// `count` people as 0.2 m cylinders in the map's free space, clear of the driven path.
void add_people(const FeatureMap& map, const std::vector<Eigen::Vector2d>& waypoints, int count, std::mt19937_64& rng,
                std::vector<Target>& clutter) {
  const auto near_path = [&](const Eigen::Vector2d& c) {
    for (std::size_t i = 0; i + 1 < waypoints.size(); ++i)
      if (point_segment_distance(c, waypoints[i], waypoints[i + 1]) < 0.7) return true;
    return false;
  };
  for (int k = 0; k < count; ++k) {
    Pose2 p = random_free_pose(map, rng, 0.5);
    for (int tries = 0; tries < 100 && near_path(p.translation()); ++tries) p = random_free_pose(map, rng, 0.5);
    if (!near_path(p.translation())) clutter.push_back(Target::cylinder(p.translation(), 0.2));
  }
}

// A log of one scan at each pose: odometry equals the truth, so segments of frames mean nothing.
SonarLog independent_scans(const Scene& scene, const std::vector<Pose2>& ring, const std::vector<Pose2>& poses,
                           const SimulatorConfig& sim, std::mt19937_64& rng) {
  const Simulator simulator(scene, sim);
  SonarLog log;
  log.sensors = ring;
  log.min_range = sim.model.min_range;
  log.max_range = sim.model.max_range;
  for (std::size_t k = 0; k < poses.size(); ++k)
    log.frames.push_back({static_cast<double>(k), poses[k], simulator.scan(ring, poses[k], rng), poses[k]});
  return log;
}

}  // namespace

int simulate(const std::vector<std::string>& args, Context& ctx) {
  std::string ring_name = "b21", model = "ideal", odometry = "default";
  std::uint64_t seed = 1;
  int random = 0, people = 0;
  po::options_description desc("echoloc simulate");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map to simulate in")
      ("poses", po::value<std::string>(), "independent scans at these truth poses: a JSON array of [x, y, theta]")
      ("random", po::value(&random), "or: N independent scans at poses drawn over the map's free space")
      ("path", po::value<std::string>(),
       "or: drive through these waypoints, a JSON array of [x, y] (odometry with drift)")
      ("model", defaulted(&model),
       "sonar: ideal (first echo, 30 deg cone, 1 cm, 5 % drop-outs) or realistic (per-type cones, multi-bounce, "
       "crosstalk, noise growing with range)")
      ("people", defaulted(&people), "N people (0.2 m cylinders, not in the map) standing in the free space")
      ("odometry", defaulted(&odometry), "for --path: default (drifting) or perfect")
      ("spacing", defaulted(0.15), "for --path: metres between frames")
      ("seed", defaulted(&seed), "random seed (noise, drop-outs, poses, people, odometry)")
      ("ring", defaulted(&ring_name), "sensor ring: b21, pioneer or nomad")
      ("range-sigma", po::value<double>(), "override: range noise at zero range, metres")
      ("dropout", po::value<double>(), "override: probability an echo is missed")
      ("max-range", po::value<double>(), "override: metres (default 10)")
      ("out", po::value<std::string>(), "output sonar log (echoloc-log/1)");
  // clang-format on
  po::variables_map vm;
  if (!parse("echoloc simulate --map M (--poses P | --random N | --path W) [options] --out LOG", desc, args, vm, ctx))
    return 0;
  if (vm.count("poses") + vm.count("random") + vm.count("path") != 1)
    throw UsageError("give exactly one of --poses FILE, --random N or --path FILE");
  if (vm.count("random") && (random < 1 || random > 1000000))
    throw UsageError("--random must be between 1 and 1000000");
  if (people < 0 || people > 10000) throw UsageError("--people must be between 0 and 10000");
  if (model != "ideal" && model != "realistic")
    throw UsageError("--model must be ideal or realistic, not '" + model + "'");
  if (odometry != "default" && odometry != "perfect")
    throw UsageError("--odometry must be default or perfect, not '" + odometry + "'");
  SimulatorConfig sim = model == "realistic" ? SimulatorConfig::realistic() : SimulatorConfig::ideal();
  if (vm.count("range-sigma")) sim.range_sigma = vm["range-sigma"].as<double>();
  if (vm.count("dropout")) sim.dropout = vm["dropout"].as<double>();
  if (vm.count("max-range")) sim.model.max_range = vm["max-range"].as<double>();
  if (!(sim.range_sigma >= 0.0) || !(sim.dropout >= 0.0 && sim.dropout <= 1.0) ||
      !(sim.model.max_range > sim.model.min_range && sim.model.max_range <= 1000.0))
    throw ConfigError("--range-sigma >= 0, 0 <= --dropout <= 1 and min range < --max-range <= 1000 are required");
  const std::string out_path = required(vm, "out");
  const FeatureMap map = read_map(required(vm, "map"));
  const Scene scene = make_scene(map);
  const std::vector<Pose2> ring = ring_by_name(ring_name);
  std::mt19937_64 rng(seed);

  std::vector<Eigen::Vector2d> waypoints;
  if (vm.count("path"))
    for (const auto& p : read_points(vm["path"].as<std::string>(), 2, "[x, y]")) waypoints.emplace_back(p[0], p[1]);
  add_people(map, waypoints, people, rng, sim.clutter);

  SonarLog log;
  if (!waypoints.empty()) {
    PathConfig path;
    path.spacing = vm["spacing"].as<double>();
    if (!(path.spacing > 0.0 && path.spacing <= 10.0)) throw UsageError("--spacing must be in (0, 10] metres");
    const OdometryConfig odo = odometry == "perfect" ? OdometryConfig::perfect() : OdometryConfig{};
    log = simulate_trajectory(scene, ring, drive_path(waypoints, path), sim, odo, rng);
  } else {
    std::vector<Pose2> poses;
    if (vm.count("poses"))
      for (const auto& p : read_points(vm["poses"].as<std::string>(), 3, "[x, y, theta]"))
        poses.push_back({p[0], p[1], p[2]});
    for (int k = 0; k < random; ++k) poses.push_back(random_free_pose(map, rng));
    log = independent_scans(scene, ring, poses, sim, rng);
  }
  write_log(log, out_path);
  return 0;
}

}  // namespace echoloc
