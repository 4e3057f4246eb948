#pragma once
// Simulated sonar scans from the same measurement model relocation uses (geometry/), extended
// with the physics of Leonard & Durrant-Whyte's regions-of-constant-depth view of a Polaroid
// ring. Per sensor, in this order:
//
//  1. Direct echoes (first order, specular). Every target reflects only along its
//     perpendicular: the foot of the perpendicular on a plane, the point of a corner or edge,
//     the nearest surface point of a cylinder (Scene::predict). It is heard only if the sensor
//     axis is within beta/2 of that perpendicular, with a cone width per target type (corners
//     are strong retro-reflectors heard over a wide cone, edges are weak diffractors heard over
//     a narrow one and only up to a shorter range), from the reflecting side, within range and
//     not occluded (geometry's Scene does that). A heard target is still missed with its
//     type's `miss` probability (independently per target). The nearest heard echo wins: the
//     receiver stops at the first echo over its threshold.
//  2. Multi-bounce (optional). If the sensor axis first meets a plane obliquely (incidence
//     outside that plane's cone, so the wall itself is silent), the pulse bounces off it
//     specularly. Mirror-image method: reflect the sensor pose across the wall's line and find
//     the nearest target that would echo to that virtual sensor (same cones, ranges, misses)
//     through the wall segment, with both legs (sensor -> bounce point -> target) unoccluded.
//     With probability `multipath.probability` that echo is heard; its range is half the
//     round-trip path, |sensor - bounce| + |bounce - target|, longer than the distance to the
//     wall. It is reported only if it arrives before any direct echo. One bounce only; a beam
//     that bounces off into nothing, or whose axis meets a cylinder first, gives no extra echo.
//  3. Crosstalk (optional). With probability `crosstalk.probability` the sensor hears another
//     sensor's ping: a uniformly chosen other sensor j of the ring; if j has a direct echo at
//     point P, the spurious range is half the bistatic path (|s_j - P| + |P - s_i|) / 2,
//     otherwise a uniform range in [min_range, crosstalk.max_range]. It wins when it arrives
//     first (shorter than the sensor's own echo, or the sensor has none).
//  4. Range noise: Gaussian with sigma = range_sigma + range_sigma_per_metre * range, the
//     result clamped to [min_range, max_range].
//  5. Drop-out: the reported echo is lost with probability `dropout`.
//
// Unmapped clutter (people, furniture) in `SimulatorConfig::clutter` is simulated as part of
// the world: a second Scene of the map's targets followed by the clutter, so clutter echoes
// and occludes (Simulator::scene()).
//
// Seeded and reproducible: all randomness comes from the generator passed in, and every sensor
// of every scan draws exactly one 64-bit number from it whatever the geometry and the
// configuration; the independent variates a sensor needs (noise, drop-out, per-target misses,
// multipath, crosstalk) are derived from that number by a counter-based hash. One sensor's
// outcome never shifts another's, and switching an effect on or off changes no other variate.
//
// Every new effect is OFF in a default-constructed SimulatorConfig: it behaves as the original
// simulator did (first echo, one cone `model.beta` for every target type, constant Gaussian
// noise `range_sigma`, drop-outs `dropout`). SimulatorConfig::ideal() is that configuration,
// SimulatorConfig::realistic() switches everything on with the values documented there.
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/pose2.h"
#include "geometry/scene.h"
#include "geometry/sensor_model.h"
#include "geometry/sonar_model.h"

namespace echoloc {

// Counter-based variates from one 64-bit draw: uniform(s) and normal(s) are fixed functions of
// (key, stream s), independent across streams (splitmix64). normal(s) uses streams s and s + 1.
struct Variates {
  std::uint64_t key = 0;
  double uniform(std::uint64_t stream) const;  // [0, 1)
  double normal(std::uint64_t stream) const;   // standard normal (Box-Muller)
};

// How one target type answers a ping. Zeros mean "as the sonar model says".
struct EchoResponse {
  double beta = 0.0;       // full visibility cone (Eq. 3.2), radians; 0 = model.beta
  double max_range = 0.0;  // metres, weak echoes fade first; 0 = model.max_range
  double miss = 0.0;       // probability that a visible target of this type is not heard
};

struct MultipathConfig {
  double probability = 0.0;  // a mirror-image echo that exists is heard with this probability
};

struct CrosstalkConfig {
  double probability = 0.0;  // chance per sensor and scan of hearing another sensor's ping
  double max_range = 3.0;    // metres: upper end of the uniform fallback range
};

struct SimulatorConfig {
  SonarModel model{.beta = 30.0 * std::numbers::pi / 180.0, .min_range = 0.15, .max_range = 10.0};
  double range_sigma = 0.01;           // metres: sigma0, noise standard deviation at zero range
  double range_sigma_per_metre = 0.0;  // k: sigma = sigma0 + k * range (Polaroid: ~0.01)
  double dropout = 0.05;               // probability that an echo that should be heard is missed

  // Per target type (all zeros: model.beta and model.max_range for every type, never missed).
  EchoResponse plane, corner, edge, cylinder;
  MultipathConfig multipath;  // off
  CrosstalkConfig crosstalk;  // off
  // Unmapped targets (people, furniture) that echo and occlude; see scatter_people and
  // furniture_box. Point targets get their wedges from the clutter's planes.
  std::vector<Target> clutter;

  const EchoResponse& response(TargetType t) const;
  // The cone and range limits used for targets of type t (zeros of EchoResponse resolved).
  SonarModel model_for(TargetType t) const;
  // The sensor model (geometry/sensor_model.h) this configuration simulates: each type's cone,
  // its detection (1 - miss) (1 - dropout), the noise sigma0 + k R (sigma0 at least 1 mm, as
  // a model needs a positive one). outlier_rate is left at the default: it follows from the
  // world (multipath, crosstalk, clutter), not from the configuration alone.
  SensorModel sensor_model() const;

  // The default: first echo, one cone for all types, 1 cm noise, 5 % drop-outs.
  static SimulatorConfig ideal();
  // Everything on, for a B21/Pioneer-class Polaroid ring indoors:
  //   cones: plane 30 deg, corner 40 deg, edge 15 deg, cylinder 30 deg (model.beta 30 deg);
  //   edges heard only up to 5 m and missed 30 % of the time;
  //   sigma = 0.01 m + 0.01 * range; drop-out 5 %; multipath 0.5; crosstalk 0.02 (3 m).
  // No clutter: add it with scatter_people / furniture_box.
  static SimulatorConfig realistic();
};

// The nearest visible target's prediction for one sensor, if any (one cone, model.beta, for
// every type; no misses, noise or other effects).
std::optional<Prediction> first_echo(const Scene& scene, const Pose2& sensor, const SonarModel& model);

enum class EchoKind {
  None,       // nothing heard (or nothing came back)
  Direct,     // a first-order specular echo
  Multipath,  // a single bounce off `mirror` to `target` and back
  Crosstalk,  // another sensor's ping
};

const char* to_string(EchoKind k);

// One sensor's outcome, with what produced it (for tests and evaluation).
struct SimulatedEcho {
  std::optional<double> range;                       // what the sensor reports: noisy, clamped; nullopt = no echo
  EchoKind kind = EchoKind::None;                    // what produced the range (also set when it was dropped)
  double true_range = 0.0;                           // noise-free range of that echo
  int target = -1;                                   // Direct / Multipath: index in Simulator::scene(); else -1
  int mirror = -1;                                   // Multipath: the plane the pulse bounced off
  int source_sensor = -1;                            // Crosstalk: the sensor whose ping was heard
  Eigen::Vector2d point = Eigen::Vector2d::Zero();   // Direct / Multipath: reflection point on `target`
  Eigen::Vector2d bounce = Eigen::Vector2d::Zero();  // Multipath: where the pulse met `mirror`
  bool dropped = false;                              // an echo was there but lost to `dropout`
};

// The simulated world (map + clutter) and the configuration, built once for many scans.
class Simulator {
 public:
  // Throws ConfigError for a value outside its documented domain.
  Simulator(const Scene& map, SimulatorConfig config);

  const Scene& scene() const { return world_; }  // map targets first, then config.clutter
  const SimulatorConfig& config() const { return config_; }
  int map_targets() const { return map_targets_; }
  bool is_clutter(int target) const { return target >= map_targets_; }

  // One scan: element i for sensor i of `ring` (robot-frame poses), robot at `robot`. Draws
  // exactly ring.size() numbers from rng.
  std::vector<SimulatedEcho> scan_detailed(std::span<const Pose2> ring, const Pose2& robot, std::mt19937_64& rng) const;
  std::vector<std::optional<double>> scan(std::span<const Pose2> ring, const Pose2& robot, std::mt19937_64& rng) const;

 private:
  SimulatorConfig config_;
  Scene world_;
  int map_targets_ = 0;
  double query_half_ = 0.0;  // widest half-cone over the target types
};

// One scan: ranges[i] for sensor i of `ring` (robot-frame poses), robot at `robot`. Builds a
// Simulator per call (with clutter that rebuilds the world's index: prefer Simulator then).
std::vector<std::optional<double>> simulate_scan(const Scene& scene, std::span<const Pose2> ring, const Pose2& robot,
                                                 const SimulatorConfig& config, std::mt19937_64& rng);

// ------------------------------------------------------------------------------- clutter

struct PeopleConfig {
  double radius = 0.2;          // metres: a person as a cylinder
  double spacing = 0.6;         // minimum distance between two people's centres
  double wall_clearance = 0.3;  // minimum gap between a person's surface and a map wall or cylinder
  double keep_clear = 0.6;      // minimum distance from a centre to the `keep_clear` path
  int max_attempts = 10000;     // rejection-sampling budget; fewer people come back if exceeded
};

// `count` people as cylinders, uniform over the `free` boxes (a box chosen with probability
// proportional to its area), apart from one another, from the occluding targets of `map` (if
// given) and from the polyline through the `keep_clear` points (e.g. the robot's waypoints; a
// single point: that point). The boxes must cover free space only: a point inside an obstacle
// far enough from its walls is not detected. Fewer than `count` come back if the attempts run
// out. Uses `rng` (rejection sampling: a varying number of draws).
std::vector<Target> scatter_people(int count, std::span<const Eigen::AlignedBox2d> free, std::mt19937_64& rng,
                                   const Scene* map = nullptr, std::span<const Eigen::Vector2d> keep_clear = {},
                                   const PeopleConfig& config = {});

// A rectangular piece of furniture: four one-sided planes reflecting outwards and the four
// convex edges at its corners, `size` (x, y extent) centred on `centre`, rotated by `angle`.
std::vector<Target> furniture_box(const Eigen::Vector2d& centre, const Eigen::Vector2d& size, double angle = 0.0);

}  // namespace echoloc
