#pragma once
// Step 4 of Algorithm 1: least-squares refinement of the robot pose (x, y, theta) over all
// matched returns, with Ceres's TinySolver (the terms of all matches as two stacked blocks:
// relocation/stacked_cost.h).
//
// For a return of range R from the sensor mounted at (s, theta_s) on the robot, with the
// robot at pose (P, theta), the sensor is at p = P + R(theta) s and the residuals are
//   range:  (R - R_hat(p)) / sigma(R),     R_hat = n . p - c         (plane face n . x = c)
//                                          R_hat = |p - q| - r       (corner, edge: r = 0;
//                                                                     cylinder: radius r)
//   bearing: e / bearing_sigma,  e = wrap(theta + theta_s - theta_t)
//   cone:    max(0, |e| - beta/2) / angle_sigma                           (Eq. 3.2)
// with theta_t the bearing of the target from p, sigma(R) the sensor model's range noise and
// beta the cone of the target's type (config.sensor, geometry/sensor_model.h). Ranges say little about heading: sensors
// on a ring look along their own offset, so turning the robot moves them across their line of sight. Heading comes from
// the bearings: the thesis takes the trial angle as "the mean of the angle to each target", and the bearing term does
// the same inside the least squares, weighed against the ranges (which win where they carry heading, e.g. the long
// lever arms of a segment's vantage points). The cone term keeps every matched sensor within hearing of its target.
#include <span>
#include <vector>

#include "geometry/scene.h"
#include "relocation/config.h"
#include "relocation/hypothesis.h"
#include "relocation/pose_at.h"
#include "relocation/solution.h"

namespace echoloc {

// The target of one residual, reduced to what the residual needs.
struct ResidualTarget {
  bool plane = true;
  Eigen::Vector2d n{0, 0};  // plane: normal towards the sensor's side
  double c = 0;             // plane: n . x = c
  Eigen::Vector2d q{0, 0};  // point or cylinder centre
  double radius = 0;
};

// The residual target of scene target t as heard by a sensor at p (the side of p picks a
// plane's face).
ResidualTarget residual_target(const Target& t, const Eigen::Vector2d& p);

struct RangeCost {
  RangeCost(const Echo& e, const ResidualTarget& t, double sigma) : e_(e), t_(t), sigma_(sigma) {}
  template <class T>
  bool operator()(const PoseAt<T>& pose, T* residual) const;
  template <class T>
  bool operator()(const T* pose, T* residual) const {
    return (*this)(PoseAt<T>(pose), residual);
  }

 private:
  Echo e_;
  ResidualTarget t_;
  double sigma_;
};

struct BearingCost {
  BearingCost(const Echo& e, const ResidualTarget& t, double beta, double bearing_sigma, double cone_sigma);
  template <class T>
  bool operator()(const PoseAt<T>& pose, T* residual) const;
  template <class T>
  bool operator()(const T* pose, T* residual) const {
    return (*this)(PoseAt<T>(pose), residual);
  }

 private:
  Echo e_;
  ResidualTarget t_;
  double half_, bearing_sigma_, cone_sigma_;
  double plane_bearing_;  // a plane's theta_t: along -n from anywhere, so found once
};

struct Refined {
  Pose2 pose;
  double rms = 0;  // root-mean-square range residual, metres
};

// Solves for the pose from `start` over `matches` (observation -> target; echoes looked up by
// observation index).
Refined refine_pose(const Scene& scene, std::span<const Echo> echoes, const std::vector<Match>& matches,
                    const Pose2& start, const RelocationConfig& config);

}  // namespace echoloc
