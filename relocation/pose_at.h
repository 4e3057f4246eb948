#pragma once
// Internal to relocation/: a pose (x, y, theta) with its rotation evaluated once, for the
// least-squares terms of a refinement, in double or ceres::Jet. A StackedCost evaluates a
// hundred or more terms at one pose; each paying for its own sine and cosine (and a bearing
// wrapped by atan2(sin, cos)) was a fifth of the terms' instructions.
#include <cmath>
#include <numbers>

#include <Eigen/Core>
#include <ceres/jet.h>

namespace echoloc {

template <class T>
struct PoseAt {
  explicit PoseAt(const T* pose) : x(pose[0]), y(pose[1]), theta(pose[2]) {
    using std::cos, std::sin;
    c = cos(theta);
    s = sin(theta);
  }
  // R(theta) v + (x, y): a point of the robot (or local map) frame in the world.
  void apply(const Eigen::Vector2d& v, T* out) const {
    out[0] = x + c * v.x() - s * v.y();
    out[1] = y + s * v.x() + c * v.y();
  }
  T x, y, theta, c, s;
};

// An angle wrapped to [-pi, pi] by whole turns: the same value as atan2(sin a, cos a) and
// derivative 1, without the trigonometry.
inline double whole_turns(double a) { return std::round(a / (2.0 * std::numbers::pi)); }
template <int N>
double whole_turns(const ceres::Jet<double, N>& a) {
  return whole_turns(a.a);
}
template <class T>
T wrapped(const T& a) {
  return a - T(2.0 * std::numbers::pi * whole_turns(a));
}

}  // namespace echoloc
