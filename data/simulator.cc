#include "data/simulator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/distances.h"
#include "geometry/errors.h"

namespace echoloc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMirrorClearance = 0.01;  // metres: bounce and target points off the mirror line

// Streams of the per-sensor Variates (target misses use kTargetStream + target index).
enum Stream : std::uint64_t {
  kNoise = 0,  // and 1
  kDropout = 2,
  kMultipath = 3,
  kCrosstalk = 4,
  kCrosstalkPartner = 5,
  kCrosstalkRange = 6,
  kTargetStream = 16,
};

Eigen::Vector2d dir(double a) { return {std::cos(a), std::sin(a)}; }

// Bounding box of the sector of radius r and half-angle `half` around heading theta at s.
Eigen::AlignedBox2d sector_box(const Eigen::Vector2d& s, double theta, double half, double r) {
  return echoloc::sector_box(s, 0.0, r, theta - half, theta + half);
}

void check_probability(double p, const std::string& name) {
  if (!(p >= 0.0 && p <= 1.0))
    throw ConfigError("simulator: " + name + " = " + std::to_string(p) + " is not a probability in [0, 1]");
}

void check_response(const EchoResponse& r, const std::string& name) {
  if (!(r.beta >= 0.0 && r.beta < 2.0 * kPi))
    throw ConfigError("simulator: " + name + ".beta must be in [0, 2 pi) (0 = model.beta)");
  if (!(r.max_range >= 0.0) || !std::isfinite(r.max_range))
    throw ConfigError("simulator: " + name + ".max_range must be >= 0 (0 = model.max_range)");
  check_probability(r.miss, name + ".miss");
}

void validate(const SimulatorConfig& c) {
  if (!(c.model.beta > 0.0 && c.model.beta < 2.0 * kPi))
    throw ConfigError("simulator: model.beta must be in (0, 2 pi)");
  if (!(c.model.min_range >= 0.0 && c.model.max_range > c.model.min_range && std::isfinite(c.model.max_range)))
    throw ConfigError("simulator: need 0 <= model.min_range < model.max_range (finite)");
  if (!(c.range_sigma >= 0.0) || !std::isfinite(c.range_sigma))
    throw ConfigError("simulator: range_sigma must be >= 0");
  if (!(c.range_sigma_per_metre >= 0.0) || !std::isfinite(c.range_sigma_per_metre))
    throw ConfigError("simulator: range_sigma_per_metre must be >= 0");
  check_probability(c.dropout, "dropout");
  check_response(c.plane, "plane");
  check_response(c.corner, "corner");
  check_response(c.edge, "edge");
  check_response(c.cylinder, "cylinder");
  check_probability(c.multipath.probability, "multipath.probability");
  check_probability(c.crosstalk.probability, "crosstalk.probability");
  if (!(c.crosstalk.max_range >= c.model.min_range) || !std::isfinite(c.crosstalk.max_range))
    throw ConfigError("simulator: crosstalk.max_range must be >= model.min_range");
}

SimulatorConfig validated(SimulatorConfig c) {
  validate(c);
  return c;
}

Scene build_world(const Scene& map, const std::vector<Target>& clutter) {
  if (clutter.empty()) return map;
  std::vector<Target> all = map.targets();
  all.insert(all.end(), clutter.begin(), clutter.end());
  return Scene(std::move(all));
}

// The first surface (plane or cylinder) met by the ray s + t d, 0 <= t <= r.
struct RayHit {
  int target = -1;
  double t = 0.0;
};

std::optional<RayHit> cast_ray(const Scene& world, const Eigen::Vector2d& s, const Eigen::Vector2d& d, double r) {
  Eigen::AlignedBox2d box(s);
  box.extend(s + r * d);
  std::vector<int> near;
  world.query(box, near);
  std::optional<RayHit> best;
  for (int k : near) {
    const Target& t = world.targets()[k];
    double hit = -1.0;
    if (t.type == TargetType::Plane) {
      const Eigen::Vector2d e = t.b - t.a, w = t.a - s;
      const double den = d.x() * e.y() - d.y() * e.x();  // cross(d, e)
      if (std::abs(den) < 1e-12) continue;               // parallel
      const double tt = (w.x() * e.y() - w.y() * e.x()) / den;
      const double u = (w.x() * d.y() - w.y() * d.x()) / den;
      if (u >= 0.0 && u <= 1.0 && tt > 0.0) hit = tt;
    } else if (t.type == TargetType::Cylinder) {
      const Eigen::Vector2d w = s - t.a;
      const double b = w.dot(d), c = w.squaredNorm() - t.radius * t.radius;
      if (c <= 0.0) continue;  // inside: not a surface this ray meets from outside
      const double disc = b * b - c;
      if (disc < 0.0) continue;
      const double tt = -b - std::sqrt(disc);
      if (tt > 0.0) hit = tt;
    }
    if (hit > 0.0 && hit <= r && (!best || hit < best->t)) best = RayHit{k, hit};
  }
  return best;
}

struct Candidate {
  int target = -1;
  Prediction p;
  Eigen::Vector2d bounce = Eigen::Vector2d::Zero();  // multipath only
};

}  // namespace

// ------------------------------------------------------------------------------ Variates

double Variates::uniform(std::uint64_t stream) const {
  std::uint64_t z = key + 0x9E3779B97F4A7C15ull * (stream + 1);  // splitmix64 at counter `stream`
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;  // [0, 1)
}

double Variates::normal(std::uint64_t stream) const {
  const double u1 = 1.0 - uniform(stream), u2 = uniform(stream + 1);  // u1 in (0, 1]
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);   // Box-Muller
}

// ------------------------------------------------------------------------- configuration

const EchoResponse& SimulatorConfig::response(TargetType t) const {
  switch (t) {
    case TargetType::Plane:
      return plane;
    case TargetType::Corner:
      return corner;
    case TargetType::Edge:
      return edge;
    case TargetType::Cylinder:
      return cylinder;
  }
  return plane;
}

SonarModel SimulatorConfig::model_for(TargetType t) const {
  const EchoResponse& r = response(t);
  SonarModel m = model;
  if (r.beta > 0.0) m.beta = r.beta;
  if (r.max_range > 0.0) m.max_range = std::min(r.max_range, model.max_range);
  return m;
}

SimulatorConfig SimulatorConfig::ideal() { return SimulatorConfig{}; }

SensorModel SimulatorConfig::sensor_model() const {
  SensorModel m;
  for (TargetType t : {TargetType::Plane, TargetType::Corner, TargetType::Edge, TargetType::Cylinder}) {
    m.response(t).cone = model_for(t).beta;
    m.response(t).detection = (1.0 - response(t).miss) * (1.0 - dropout);
  }
  m.sigma0 = std::max(range_sigma, 0.001);
  m.sigma_per_metre = range_sigma_per_metre;
  return m;
}

SimulatorConfig SimulatorConfig::realistic() {
  constexpr double deg = kPi / 180.0;
  SimulatorConfig c;
  c.model = {.beta = 30.0 * deg, .min_range = 0.15, .max_range = 10.0};
  c.range_sigma = 0.01;
  c.range_sigma_per_metre = 0.01;
  c.dropout = 0.05;
  c.plane = {.beta = 30.0 * deg, .max_range = 0.0, .miss = 0.0};
  c.corner = {.beta = 40.0 * deg, .max_range = 0.0, .miss = 0.0};
  c.edge = {.beta = 15.0 * deg, .max_range = 5.0, .miss = 0.3};
  c.cylinder = {.beta = 30.0 * deg, .max_range = 0.0, .miss = 0.0};
  c.multipath.probability = 0.5;
  c.crosstalk = {.probability = 0.02, .max_range = 3.0};
  return c;
}

const char* to_string(EchoKind k) {
  switch (k) {
    case EchoKind::None:
      return "none";
    case EchoKind::Direct:
      return "direct";
    case EchoKind::Multipath:
      return "multipath";
    case EchoKind::Crosstalk:
      return "crosstalk";
  }
  return "?";
}

// ----------------------------------------------------------------------------- first_echo

std::optional<Prediction> first_echo(const Scene& scene, const Pose2& sensor, const SonarModel& model) {
  // Every reflection point the sensor can hear lies within max_range inside its cone.
  const Eigen::AlignedBox2d box = sector_box(sensor.translation(), sensor.theta, 0.5 * model.beta, model.max_range);
  std::vector<int> near;
  scene.query(box, near);
  std::optional<Prediction> best;
  for (int t : near) {
    const Prediction p = scene.predict(sensor, t, model);
    if (p.visible() && (!best || p.range < best->range)) best = p;
  }
  return best;
}

// ------------------------------------------------------------------------------ Simulator

Simulator::Simulator(const Scene& map, SimulatorConfig config)
    : config_(validated(std::move(config))),
      world_(build_world(map, config_.clutter)),
      map_targets_(static_cast<int>(map.targets().size())) {
  for (TargetType t : {TargetType::Plane, TargetType::Corner, TargetType::Edge, TargetType::Cylinder}) {
    const SonarModel m = config_.model_for(t);
    query_half_ = std::max(query_half_, 0.5 * m.beta);
  }
}

namespace {

// The per-scan work, with the world and configuration at hand.
struct ScanContext {
  const Scene& world;
  const SimulatorConfig& config;
  double query_half;

  bool missed(const Variates& v, int target) const {
    const double miss = config.response(world.targets()[target].type).miss;
    return miss > 0.0 && v.uniform(kTargetStream + static_cast<std::uint64_t>(target)) < miss;
  }

  // The nearest heard first-order echo: Scene::predict with the type's cone and range limits,
  // occlusion tested only for candidates nearer than the best so far.
  std::optional<Candidate> direct(const Pose2& sensor, const Variates& v) const {
    const Eigen::Vector2d s = sensor.translation();
    std::vector<int> near;
    world.query(sector_box(s, sensor.theta, query_half, config.model.max_range), near);
    std::optional<Candidate> best;
    for (int k : near) {
      const Target& t = world.targets()[k];
      const SonarModel m = config.model_for(t.type);
      const Prediction p = target_geometry(s, t);
      if (!p.visible() || !in_cone(sensor.theta, p.theta_t, m.beta)) continue;
      if (p.range < m.min_range || p.range > m.max_range) continue;
      if (best && p.range >= best->p.range) continue;
      if (missed(v, k) || world.occluded(s, p.point, k)) continue;
      best = Candidate{k, p};
    }
    return best;
  }

  // The mirror-image echo through the plane the sensor axis meets first, if it meets one
  // obliquely. `mirror` receives that plane.
  std::optional<Candidate> multipath(const Pose2& sensor, const Variates& v, int& mirror) const {
    const Eigen::Vector2d s = sensor.translation(), d = dir(sensor.theta);
    const std::optional<RayHit> hit = cast_ray(world, s, d, config.model.max_range);
    if (!hit) return std::nullopt;
    const Target& w = world.targets()[hit->target];
    if (w.type != TargetType::Plane) return std::nullopt;
    // The wall must face the sensor (reflecting side) and be met outside its cone.
    if (target_geometry(s, w).visibility == Visibility::WrongSide) return std::nullopt;
    const Eigen::Vector2d e = (w.b - w.a).normalized();
    Eigen::Vector2d n(-e.y(), e.x());
    const double hs = (s - w.a).dot(n);
    if (hs < 0.0) n = -n;  // n points to the sensor's side
    const double incidence = std::acos(std::clamp(std::abs(d.dot(n)), 0.0, 1.0));
    if (incidence <= 0.5 * config.model_for(TargetType::Plane).beta) return std::nullopt;

    // The virtual sensor: s and its axis reflected across the wall's line.
    const double h = std::abs(hs);
    const Eigen::Vector2d sv = s - 2.0 * h * n;
    const Eigen::Vector2d dv = d - 2.0 * d.dot(n) * n;
    const double thv = std::atan2(dv.y(), dv.x());
    std::vector<int> near;
    world.query(sector_box(sv, thv, query_half, config.model.max_range), near);
    std::optional<Candidate> best;
    for (int k : near) {
      if (k == hit->target) continue;
      const Target& t = world.targets()[k];
      const SonarModel m = config.model_for(t.type);
      const Prediction p = target_geometry(sv, t);
      if (!p.visible() || !in_cone(thv, p.theta_t, m.beta)) continue;
      if (p.range < m.min_range || p.range > m.max_range) continue;
      if (best && p.range >= best->p.range) continue;
      const double hp = (p.point - w.a).dot(n);  // the target must be on the real side
      if (hp <= kMirrorClearance) continue;
      const double tb = h / (h + hp);  // where the path sv -> P crosses the wall's line
      const Eigen::Vector2d bounce = sv + tb * (p.point - sv);
      const double u = (bounce - w.a).dot(w.b - w.a) / (w.b - w.a).squaredNorm();
      const double margin = kMirrorClearance / (w.b - w.a).norm();
      if (u <= margin || u >= 1.0 - margin) continue;  // the bounce must land on the wall
      if (missed(v, k)) continue;
      if (world.occluded(s, bounce, hit->target) || world.occluded(bounce, p.point, hit->target)) continue;
      best = Candidate{k, p, bounce};
    }
    if (best) mirror = hit->target;
    return best;
  }
};

}  // namespace

std::vector<SimulatedEcho> Simulator::scan_detailed(std::span<const Pose2> ring, const Pose2& robot,
                                                    std::mt19937_64& rng) const {
  const std::size_t n = ring.size();
  const SimulatorConfig& c = config_;
  const ScanContext ctx{world_, c, query_half_};
  std::vector<Variates> var(n);
  for (Variates& v : var) v.key = rng();  // exactly one draw per sensor, whatever happens next
  std::vector<Pose2> sensors(n);
  for (std::size_t i = 0; i < n; ++i) sensors[i] = robot.compose(ring[i]);

  // Pass 1: each sensor's own echo (direct, or a multi-bounce arriving first).
  std::vector<std::optional<Candidate>> direct(n);
  std::vector<SimulatedEcho> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    direct[i] = ctx.direct(sensors[i], var[i]);
    SimulatedEcho& e = out[i];
    if (direct[i]) {
      e.kind = EchoKind::Direct;
      e.true_range = direct[i]->p.range;
      e.target = direct[i]->target;
      e.point = direct[i]->p.point;
    }
    if (c.multipath.probability > 0.0 && var[i].uniform(kMultipath) < c.multipath.probability) {
      int mirror = -1;
      const std::optional<Candidate> m = ctx.multipath(sensors[i], var[i], mirror);
      if (m && (e.kind == EchoKind::None || m->p.range < e.true_range)) {
        e.kind = EchoKind::Multipath;
        e.true_range = m->p.range;
        e.target = m->target;
        e.mirror = mirror;
        e.point = m->p.point;
        e.bounce = m->bounce;
      }
    }
  }

  // Pass 2: crosstalk, noise and drop-outs.
  for (std::size_t i = 0; i < n; ++i) {
    SimulatedEcho& e = out[i];
    const Variates& v = var[i];
    if (c.crosstalk.probability > 0.0 && v.uniform(kCrosstalk) < c.crosstalk.probability) {
      double r = -1.0;
      int source = -1;
      if (n > 1) {
        std::size_t j = std::min(static_cast<std::size_t>(v.uniform(kCrosstalkPartner) * (n - 1)), n - 2);
        if (j >= i) ++j;
        if (direct[j]) {
          const Eigen::Vector2d& p = direct[j]->p.point;
          r = 0.5 * ((sensors[j].translation() - p).norm() + (p - sensors[i].translation()).norm());
          source = static_cast<int>(j);
        }
      }
      if (source < 0) {
        r = c.model.min_range + v.uniform(kCrosstalkRange) * (c.crosstalk.max_range - c.model.min_range);
      }
      if (r >= c.model.min_range && r <= c.model.max_range && (e.kind == EchoKind::None || r < e.true_range)) {
        e.kind = EchoKind::Crosstalk;
        e.true_range = r;
        e.target = -1;
        e.mirror = -1;
        e.source_sensor = source;
        e.point = e.bounce = Eigen::Vector2d::Zero();
      }
    }
    if (e.kind == EchoKind::None) continue;
    const double sigma = c.range_sigma + c.range_sigma_per_metre * e.true_range;
    const double z = v.normal(kNoise);
    if (v.uniform(kDropout) < c.dropout) {
      e.dropped = true;
      continue;
    }
    e.range = std::clamp(e.true_range + sigma * z, c.model.min_range, c.model.max_range);
  }
  return out;
}

std::vector<std::optional<double>> Simulator::scan(std::span<const Pose2> ring, const Pose2& robot,
                                                   std::mt19937_64& rng) const {
  std::vector<std::optional<double>> ranges;
  ranges.reserve(ring.size());
  for (const SimulatedEcho& e : scan_detailed(ring, robot, rng)) ranges.push_back(e.range);
  return ranges;
}

std::vector<std::optional<double>> simulate_scan(const Scene& scene, std::span<const Pose2> ring, const Pose2& robot,
                                                 const SimulatorConfig& config, std::mt19937_64& rng) {
  return Simulator(scene, config).scan(ring, robot, rng);
}

// -------------------------------------------------------------------------------- clutter

std::vector<Target> scatter_people(int count, std::span<const Eigen::AlignedBox2d> free, std::mt19937_64& rng,
                                   const Scene* map, std::span<const Eigen::Vector2d> keep_clear,
                                   const PeopleConfig& config) {
  if (count < 0) throw ConfigError("scatter_people: count must be >= 0");
  if (!(config.radius > 0.0)) throw ConfigError("scatter_people: radius must be positive");
  std::vector<double> area;
  double total = 0.0;
  for (const Eigen::AlignedBox2d& b : free) {
    const double a = b.isEmpty() ? 0.0 : b.volume();
    area.push_back(a);
    total += a;
  }
  std::vector<Target> people;
  if (count == 0 || !(total > 0.0)) return people;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<int> near;
  for (int attempt = 0; attempt < config.max_attempts && static_cast<int>(people.size()) < count; ++attempt) {
    double pick = unit(rng) * total;
    std::size_t k = 0;
    while (k + 1 < area.size() && pick >= area[k]) pick -= area[k++];
    const Eigen::AlignedBox2d& box = free[k];
    const Eigen::Vector2d c = box.min() + box.sizes().cwiseProduct(Eigen::Vector2d(unit(rng), unit(rng)));
    bool ok = true;
    for (const Target& p : people) ok = ok && (p.a - c).norm() >= config.spacing;
    for (std::size_t k = 0; k < keep_clear.size(); ++k) {
      const Eigen::Vector2d& a = keep_clear[k];
      const Eigen::Vector2d& b = k + 1 < keep_clear.size() ? keep_clear[k + 1] : a;
      ok = ok && point_segment_distance(c, a, b) >= config.keep_clear;
    }
    if (ok && map) {
      const double reach = config.radius + config.wall_clearance;
      Eigen::AlignedBox2d around(c);
      around.extend(c + Eigen::Vector2d::Constant(reach));
      around.extend(c - Eigen::Vector2d::Constant(reach));
      near.clear();
      map->query(around, near);
      for (int t : near) {
        const Target& w = map->targets()[t];
        if (w.type == TargetType::Plane) {
          ok = ok && point_segment_distance(c, w.a, w.b) >= reach;
        } else if (w.type == TargetType::Cylinder) {
          ok = ok && (w.a - c).norm() - w.radius >= reach;
        }
      }
    }
    if (ok) people.push_back(Target::cylinder(c, config.radius));
  }
  return people;
}

std::vector<Target> furniture_box(const Eigen::Vector2d& centre, const Eigen::Vector2d& size, double angle) {
  if (!(size.x() > 0.0 && size.y() > 0.0)) throw ConfigError("furniture_box: size must be positive");
  const Pose2 frame{centre.x(), centre.y(), angle};
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  // Counter-clockwise: the inside is on the left, so each face reflects to its right.
  const Eigen::Vector2d v[4] = {frame.transform({-hx, -hy}), frame.transform({hx, -hy}), frame.transform({hx, hy}),
                                frame.transform({-hx, hy})};
  std::vector<Target> box;
  for (int k = 0; k < 4; ++k) box.push_back(Target::plane(v[k], v[(k + 1) % 4], FreeSide::Right));
  for (int k = 0; k < 4; ++k) box.push_back(Target::edge(v[k]));
  return box;
}

}  // namespace echoloc
