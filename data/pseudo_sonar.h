#pragma once
// Pseudo-sonar: the returns a Polaroid-style sonar ring would have given, derived from real
// laser scans (`echoloc import carmen`), so that relocation runs on real buildings, clutter
// and paths driven although no sonar was recorded.
//
// Each laser scan is cut into straight pieces, vertices, free ends and arcs (maps/scan_lines.h)
// in the robot frame, the laser at the ring's centre. A sonar hears, like the model relocation
// assumes (geometry/sonar_model.h, Eq. 3.1-3.2) and like the realistic simulator
// (data/simulator.h):
//  - a wall (a piece, or a straight cluster too sparse for one: a wall at grazing incidence)
//    only along its perpendicular: the foot of the perpendicular from the
//    sensor must lie on the piece and within plane_beta/2 of the sensor axis (Eq. 3.2), the
//    sensor on the side the laser saw the piece from. Range: the perpendicular distance. At
//    grazing incidence the foot leaves the cone and the wall is silent;
//  - a concave vertex (a corner, a strong retro-reflector) within corner_beta/2 of the axis;
//  - a convex vertex or a free end of a surface (a door jamb, the end of a wall: an edge, a weak
//    diffractor) within edge_beta/2 and up to edge_max_range;
//  - an arc (a pillar, a bin, a leg: a cylinder) along the line to its centre, within
//    cylinder_beta/2; range to its surface;
//  - clutter, a cluster of min_clutter_points or more, at most clutter_max_size across, that
//    is neither straight nor round (people, chairs, plants): its nearest point within
//    clutter_beta/2 of the axis, up to clutter_max_range (diffuse echoes are weak, like
//    edges). Larger clusters without a straight piece (rough or broken surfaces) are silent,
//    as the specular model has it.
// The nearest echo in [min_range, max_range] wins (the receiver stops at the first echo); its
// range gets Gaussian noise of sigma = range_sigma + range_sigma_per_metre * range (the laser's
// own noise, about 1 cm, is already in it) and is clamped to the limits. Not modelled:
// multi-bounce, crosstalk, drop-outs, occlusion between the sensor and a target the laser saw
// (the laser's line of sight, 0.26 m away, stands in for the sonar's).
//
// Only sensors whose main lobe (view_beta, the plane cone: where walls are heard) lies inside
// the laser's field of view, from its first to its last beam, are kept: a sensor looking where
// the laser did not would miss what it should hear. Targets in the part of a wider cone (a
// corner's) outside the view are not heard. With the 180-degree front lasers of the Radish
// logs that is 10 or 11 of a B21's 24 sonars: -75..+75 degrees for a 361-beam scan (-90..+90),
// -75..+60 for a 180-beam one (-90..+89: the +75 sonar's lobe would reach +90).
//
// Its own sensor model (geometry/sensor_model.h; PseudoSonarConfig::sensor_model()): the cones
// above per type, detection 1 within them (no drop-outs; edges only up to edge_max_range),
// sigma = max(range_sigma, 1 cm: the laser's own noise) + range_sigma_per_metre * R, and as
// outliers the clutter echoes (people, chairs) and what the extracted map lacks. With the
// defaults that is SensorModel::polaroid()'s cones and noise: the relocator's default model is
// this pseudo-sonar's, and `echoloc calibrate` on a real log measures how far the map and the
// log depart from it (docs/sensor-model.md).
//
// Truth is the scan's pose (SLAM-corrected in the Radish logs). Those logs carry no raw
// odometry, so odometry is derived from the increments of the truth with data/odometry.h's
// drift model (OdometryConfig; seeded).
#include <array>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "data/carmen.h"
#include "data/odometry.h"
#include "data/sonar_log.h"
#include "geometry/sensor_model.h"
#include "maps/scan_lines.h"

namespace echoloc {

struct PseudoSonarConfig {
  static constexpr double kDeg = std::numbers::pi / 180.0;
  // Full cone widths per kind of target (as SimulatorConfig::realistic()).
  double plane_beta = 30.0 * kDeg, corner_beta = 40.0 * kDeg, edge_beta = 15.0 * kDeg;
  double cylinder_beta = 30.0 * kDeg, clutter_beta = 30.0 * kDeg;
  double view_beta = 30.0 * kDeg;             // must lie inside the laser's view for a sensor to be kept
  double edge_max_range = 5.0;                // metres: edges are weak
  int min_clutter_points = 3;                 // smaller clusters are laser noise (mixed pixels at depth jumps)
  double clutter_max_size = 0.6;              // metres: larger unstructured clusters are silent
  double clutter_max_range = 5.0;             // metres: diffuse echoes are weak
  double min_range = 0.15, max_range = 10.0;  // metres, the sonar's limits
  double laser_max_range = 50.0;              // metres: laser readings at or beyond (or the scan's max) are no return
  double range_sigma = 0.0, range_sigma_per_metre = 0.01;  // added noise, metres and per metre
  ScanLinesConfig scan;                                    // how the laser scan is cut into structure

  // The model this pseudo-sonar realises (see the header comment); outlier_rate is the default's.
  SensorModel sensor_model() const;

  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

enum class PseudoEchoKind { None, Plane, Corner, Edge, Cylinder, Clutter };

const char* to_string(PseudoEchoKind k);

struct PseudoEcho {
  std::optional<double> range;  // reported (noisy, clamped); nullopt = no echo
  PseudoEchoKind kind = PseudoEchoKind::None;
  double true_range = 0.0;                          // before noise
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // reflection point, robot frame
};

// The echo of each sensor (robot-frame poses) for one laser scan in the robot frame
// (data/laser_points.h with the identity pose, up to laser_max_range). Draws exactly
// sensors.size() numbers from rng.
std::vector<PseudoEcho> pseudo_echoes(const ScanPoints& laser, std::span<const Pose2> sensors,
                                      const PseudoSonarConfig& config, std::mt19937_64& rng);

// Indices of the ring's sensors whose view_beta cone lies inside [fov_from, fov_to] (robot frame).
std::vector<int> sensors_in_view(std::span<const Pose2> ring, double fov_from, double fov_to,
                                 const PseudoSonarConfig& config);

// How many frames x sensors heard each kind of echo (indexed by PseudoEchoKind; None: no echo).
struct PseudoSonarCounts {
  std::array<std::size_t, 6> by_kind{};
};

// The echoloc-log/1 of the scans scans[offset], scans[offset + every], ...: the sensors of
// `ring` in the first scan's field of view, one frame per scan with truth (the scan's pose) and
// odometry (integrate_odometry from the truth). Throws ConfigError if no sensor is in view.
SonarLog pseudo_sonar_log(const CarmenLog& carmen, std::span<const Pose2> ring, const PseudoSonarConfig& config,
                          const OdometryConfig& odometry, std::uint64_t seed, int every = 1, int offset = 0,
                          PseudoSonarCounts* counts = nullptr);

}  // namespace echoloc
