#pragma once
// Steps 3-4 of Algorithm 1 around a known pose: one frame's returns matched at a predicted
// pose and the pose updated, for a hypothesis carried along the odometry (pipeline/track.h).
//
// A belief is a pose with its covariance. Between frames it moves by the odometry increment
// and its covariance grows by the odometry model (data/odometry.h: random errors whose
// variance grows with the distance driven and the angle turned, plus the systematic scale and
// curvature errors as noise over one step):
//   x_k = x_{k-1} (+) u_k,   P_k = F P_{k-1} F^T + G Q(u_k) G^T.
// At a frame, each return of range z from the sensor mounted at s on the robot is matched
// (step 3) to the visible target whose predicted range h(x) (the sonar model of thesis 3.1,
// with a cone per target type, Eq. 3.2) gives the smallest normalised innovation
//   nu^2 / S,  nu = z - h(x),  S = H P H^T + sigma(z)^2,  sigma(z) = sigma0 + k z  (Eq. 3.3 as
// a chi-square gate from the noise model rather than a fixed r_e), and the pose is refined by
// least squares against the prediction (step 4 with the odometry as a prior: an iterated
// extended Kalman update, the matches redone at the refined pose):
//   x = argmin (x - x_k)^T P_k^-1 (x - x_k) + sum_targets nu_t(x)^T R_t^-1 nu_t(x),
//   R_t = diag(sigma(z_i)^2) + sigma_m^2 1 1^T over the returns i matched to target t: they
//   share that target's map error sigma_m, so a wall heard by four sonars is not four times as
//   sure of its own position (without this, on a later visit's map the pose takes the map's
//   bias with a confident covariance: docs/track.md).
// The frame's likelihood under the hypothesis is the beam model's (Thrun et al., Probabilistic
// Robotics, 6.3), evaluated at the predicted pose: a matched return is a hit, N(nu; 0, S)
// times the target type's detection probability, or clutter; a return that is not matched is
// clutter; and a sensor that heard nothing, or heard beyond the first target its cone should
// have heard, pays that target's miss probability. Those negative terms are what tells a
// look-alike place from the right one in a corridor.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "data/odometry.h"
#include "geometry/pose2.h"
#include "geometry/scene.h"
#include "geometry/sensor_model.h"

namespace echoloc {

struct PoseBelief {
  Pose2 pose;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  // of (x, y, theta)
};

// The sonar as the tracker hears it: per target type, the full cone within which it is heard
// (Eq. 3.2) and how often it is heard there; range noise; the clutter share. Defaults: the
// Polaroid ring of data/simulator.h's realistic model and data/pseudo_sonar.h (planes and
// cylinders 30 deg, corners 40, edges 15 up to 5 m; 1 cm + 1 % of range).
struct BeamModel {
  double cone[4] = {30.0, 40.0, 15.0, 30.0};  // degrees, by TargetType
  // P(heard | the first target in its cone), by TargetType. Measured at the true poses of the
  // real logs (docs/track.md): planes 0.53-0.79, corners 0.33-0.41, edges 0.42-0.52, pillars
  // 0.54-0.62 (simulated drives: 0.93, 0.84, 0.72, 0.88); the lowest, so that a map's gaps do
  // not condemn the right place.
  double detection[4] = {0.5, 0.3, 0.4, 0.5};
  double edge_max_range = 5.0;                              // metres: edges are weak
  double range_sigma = 0.01, range_sigma_per_metre = 0.01;  // sigma(z) = range_sigma + k z
  double map_sigma = 0.03;                                  // metres: a mapped surface's own error
  double clutter = 0.3;                                     // share of returns from unmapped things
  double gate = 9.0;                                        // chi-square gate on nu^2 / S (1 dof: 99.7 %)
  double min_range = 0.0, max_range = 10.0;                 // metres, the log's

  double cone_rad(TargetType t) const;
  // The cones and range noise of the relocator's sensor model (geometry/sensor_model.h: one
  // definition), and its detection rates too when `detection` (a calibrated model: the
  // defaults above are deliberately lower than the default model's).
  void use(const SensorModel& sensor, bool detection);
  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

// One frame's returns as the tracker needs them: each sensor's mount on the robot and its
// range (NaN: no echo).
struct FrameReturns {
  std::span<const Pose2> sensors;
  std::span<const double> ranges;
};

struct FrameUpdate {
  PoseBelief posterior;       // after the update (the prior where nothing matched)
  double log_likelihood = 0;  // of the frame's returns at the predicted pose (beam model)
  double log_null = 0;        // of the same returns if all were clutter (the "nowhere" model)
  int returns = 0;            // echoes in the frame
  int matched = 0;            // of them, matched to a map target
  // What log_likelihood - log_null is expected to be if the predicted pose is right, and its
  // variance: each sensor that should hear a target (the first in its cone) hears it with the
  // type's detection probability or misses it (a Bernoulli per sensor; clutter adds nothing
  // over the "nowhere" model). A hypothesis far below this explains less than the right place
  // would: it has slid or was never right (pipeline/track.h searches again).
  double expected_fit = 0, expected_fit_var = 0;
};

// Moves a belief by the odometry increment `delta` (in the robot frame of the earlier pose),
// its covariance grown by the odometry model.
PoseBelief predict(const PoseBelief& belief, const Pose2& delta, const OdometryConfig& odometry);

// Matches the frame's returns at the predicted belief, scores them and updates the belief.
FrameUpdate update(const Scene& scene, const PoseBelief& predicted, const FrameReturns& frame, const BeamModel& model);

}  // namespace echoloc
