#pragma once
// Configuration of local-map building (local_mapping/local_map.h), with documented defaults.
#include <numbers>

#include "geometry/sensor_model.h"

namespace echoloc {

struct LocalMapConfig {
  static constexpr double kDeg = std::numbers::pi / 180.0;

  // Visibility angles of a sonar, full width (as RelocationConfig::sensor): a return constrains
  // its target to lie within +-beta/2 of the sensor axis (Eq. 3.2), beta for walls and
  // point_beta for corners, edges and cylinders (0: beta). (0, pi). use() sets both from a
  // sensor model (the plane cone, the widest point cone).
  double beta = 50.0 * kDeg;
  double point_beta = 0.0;
  double point_cone() const { return point_beta > 0.0 ? point_beta : beta; }
  void use(const SensorModel& sensor) {
    beta = sensor.cone(TargetType::Plane);
    point_beta = sensor.widest_point_cone();
  }
  // A return is consistent with a feature when its range is within this tolerance of the
  // feature's predicted range: range_tolerance + range_tolerance_per_metre * R
  // + drift_per_metre * (odometry path from the return's frame to the last frame), metres.
  double range_tolerance = 0.04;            // > 0
  double range_tolerance_per_metre = 0.01;  // >= 0, sonar noise grows with range
  double drift_per_metre = 0.02;            // >= 0, odometry drift grows with distance travelled
  // Returns beyond this range are not fused (metres, > 0): long sonar paths are mostly
  // multipath or misses.
  double max_range = 8.0;
  // Two returns hypothesise a feature together only if their sensors are between these
  // distances apart (metres): closer, the common tangent or intersection is ill-conditioned;
  // farther, they rarely see one target.
  double min_pair_baseline = 0.05;
  double max_pair_baseline = 0.6;
  // A feature needs at least this many consistent returns (>= 3: two returns always admit
  // both a common tangent and a common point, so only a third can tell plane from point),
  // seen from sensor positions spread over at least min_view_baseline metres (> 0).
  int min_support = 4;
  double min_view_baseline = 0.20;
  // A fit is accepted only if the rms of its range residuals, each divided by its return's
  // tolerance, is at most this: a line through returns of two different walls can pass within
  // tolerance of each, but not near the middle of every one. (0, 1].
  double max_normalized_rms = 0.5;
  // A plane's specular points more than this far apart along the line split it into separate
  // walls (collinear pieces with a doorway between; metres, > 0).
  double max_plane_gap = 0.6;
  // Cylinders: a point feature whose views span at least min_cylinder_view_angle around it is
  // also fitted as a circle; it is kept as a cylinder when the radius is at least
  // min_cylinder_radius (metres) and the fit explains the returns better.
  double min_cylinder_view_angle = 60.0 * kDeg;
  double min_cylinder_radius = 0.05;
  double max_cylinder_radius = 1.0;

  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

}  // namespace echoloc
