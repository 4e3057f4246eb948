#pragma once
// A segment refined as a short trajectory, not a rigid body (docs/segments.md).
//
// A segment's returns are carried into its last frame by odometry, and odometry drifts: after
// 20 m the model of data/odometry.h puts a frame's position 0.66 m off (carried_sigma). One rigid
// pose for all the returns is then a compromise between the frames. Here the segment is cut into
// keyframes, one per `spacing` metres of travel (the frames whose `travelled` falls in
// [k spacing, (k + 1) spacing)), and each keyframe j gets a pose X_j of its own: where the last
// frame's robot is, as keyframe j's returns see it (a return of j has its sensor at
// X_j * sensor, as step 3 places it at one pose). With exact odometry every X_j is the same.
// The poses are solved for with Ceres over two kinds of terms:
//  - each matched return ties its keyframe's pose to its map feature: the range, bearing and
//    cone residuals of step 4 (relocation/refine.h), the range weighed by the sensor's sigma;
//  - each pair of consecutive keyframes j (newer) and k (older) is tied by an odometry factor,
//    written as in Ceres's pose_graph_2d example on the keyframes' centres: with c_j the mean
//    sensor position of keyframe j's frames (in the last frame, by odometry) and node pose
//    Y_j = (p_j, theta_j), p_j = P_j + R(theta_j) c_j, the measured relative pose is
//    (c_k - c_j, 0), and
//      r_p     = R(theta_j)^T (p_k - p_j) - (c_k - c_j)
//      r_theta = wrap(theta_k - theta_j)          (the angle-wrapping of pose_graph_2d)
//      r = (r_p / sigma_p, r_theta / sigma_theta)
//    sigma_p and sigma_theta are the odometry model's for the drive between the two
//    (trajectory_link_sigma). A heading error at j turns every older keyframe about p_j, so the
//    chain reproduces the lateral drift of data/odometry.h's carried_sigma.
// Matching alternates with solving (refine_rounds times, or until the matches stop changing):
// the first matching gates each return by the odometry it carried (relocation/config.h), later
// ones at its keyframe's solved pose by r_e. The answer is X_0, the last keyframe's pose (the
// last frame's).
#include <span>
#include <vector>

#include "data/observations.h"
#include "geometry/scene.h"
#include "relocation/config.h"
#include "relocation/solution.h"

namespace echoloc {

struct TrajectoryFit {
  Pose2 pose;                     // the robot at the last frame (X_0)
  int matches = 0;                // returns matched at their keyframes' poses
  double rms = 0.0;               // their range residuals, metres
  std::vector<Match> assignment;  // observation -> target
  std::vector<Pose2> keyframes;   // X_j, the last keyframe first
  std::vector<double> travelled;  // each keyframe's mean `travelled`, metres
};

// Odometry-factor sigmas for driving `metres` (and turning `radians`) between two keyframes of a
// segment driven `segment` metres in all (data/odometry.h): the random parts grow with the link,
//   sigma_p^2     = sigma_t^2 d + sigma_h^2 d^3 / 3 + s^2 d D
//   sigma_theta^2 = sigma_h^2 d + b^2 d D + sigma_r^2 |a| + (s_r a)^2
// and the systematic ones (s, b: translation_scale, curvature_bias) are spread over the links so
// that the segment's D of them add up to the (s D)^2 and (b D)^2 of carried_sigma.
struct LinkSigma {
  double position = 0.0, heading = 0.0;
};
LinkSigma trajectory_link_sigma(const OdometryConfig& odometry, double metres, double radians, double segment);

// The odometry factor above, for ceres::AutoDiffCostFunction<OdometryFactor, 3, 3, 3>
// (parameters: X_j, then X_k).
struct OdometryFactor {
  OdometryFactor(const Eigen::Vector2d& cj, const Eigen::Vector2d& ck, const LinkSigma& sigma)
      : cj_(cj), ck_(ck), sigma_(sigma) {}
  template <class T>
  bool operator()(const T* xj, const T* xk, T* r) const;

 private:
  Eigen::Vector2d cj_, ck_;
  LinkSigma sigma_;
};

// Refines the segment's trajectory from the rigid pose `start` (the last frame's robot pose), with
// a keyframe every `spacing` metres. A scan (one keyframe) is refined as one pose.
TrajectoryFit refine_trajectory(const Scene& scene, std::span<const Observation> observations, const Pose2& start,
                                const RelocationConfig& config, double spacing = 1.0);

}  // namespace echoloc
