#pragma once
// Rigid 2-D poses (x, y, theta), angles in radians, counter-clockwise (REP 103).
#include <span>

#include <Eigen/Core>

namespace echoloc {

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

struct Pose2 {
  double x = 0.0, y = 0.0, theta = 0.0;

  Eigen::Vector2d translation() const { return {x, y}; }
  // The point p, given in this pose's frame, expressed in the parent frame.
  Eigen::Vector2d transform(const Eigen::Vector2d& p) const;
  // The parent-frame point p expressed in this pose's frame.
  Eigen::Vector2d inverse_transform(const Eigen::Vector2d& p) const;
  // this * other: `other` is given in this pose's frame.
  Pose2 compose(const Pose2& other) const;
  Pose2 inverse() const;
  bool finite() const;
};

// Mean of angles on the circle (atan2 of the summed unit vectors).
double circular_mean(std::span<const double> angles);

}  // namespace echoloc
