#pragma once
// The sonar measurement model of thesis section 3.1 for one sensor pose and one target.
//
// A specular target returns an echo only along the perpendicular from the sensor: the range is
// the perpendicular distance to a plane, the distance to a corner or edge, and the distance to
// a cylinder's surface. The echo is heard only if the sensor axis points within beta/2 of the
// bearing theta_t of that perpendicular (Eq. 3.2, the sensor orientation constraint), the
// sensor is on a reflecting side of the target (a plane's free side, a corner's or edge's free
// wedge), the range is within the sensor's limits, and no wall or cylinder is in the way
// (occlusion: see Scene).
#include <numbers>

#include <Eigen/Core>

#include "geometry/pose2.h"
#include "geometry/target.h"

namespace echoloc {

struct SonarModel {
  double beta = 50.0 * std::numbers::pi / 180.0;  // visibility angle, full width (Eq. 3.2)
  double min_range = 0.0;                         // metres; returns below are not sensed
  double max_range = 10.0;                        // metres; from the log in practice
};

enum class Visibility {
  Visible,
  WrongSide,     // behind a one-sided plane, or outside a corner's / edge's free wedge
  OffSegment,    // the perpendicular from the sensor misses the plane segment
  InsideTarget,  // the sensor is inside a cylinder
  OutOfCone,     // Eq. 3.2 fails
  OutOfRange,    // below min_range or above max_range
  Occluded,      // a wall or cylinder lies between sensor and reflection point
};

const char* to_string(Visibility v);

struct Prediction {
  double range = 0.0;                               // predicted range R_hat
  double theta_t = 0.0;                             // bearing of the reflection point from the sensor (Eq. 3.2)
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // reflection point on the target
  Visibility visibility = Visibility::Visible;
  bool visible() const { return visibility == Visibility::Visible; }
};

// Eq. 3.2, sensor orientation constraint: theta_t - beta/2 <= theta_s <= theta_t + beta/2.
bool in_cone(double theta_s, double theta_t, double beta);

// Range, theta_t and reflection point of `t` from a sensor at `sensor`, with the free-side,
// segment and wedge tests (exact predicates) but without the cone, range limits or occlusion.
Prediction target_geometry(const Eigen::Vector2d& sensor, const Target& t);

// target_geometry without theta_t (left 0): the search's hot path tests cones with vectors.
Prediction reflection(const Eigen::Vector2d& sensor, const Target& t);

}  // namespace echoloc
