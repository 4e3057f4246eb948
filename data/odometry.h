#pragma once
// Wheel odometry with realistic drift, for simulated trajectories.
//
// Each true increment between two frames (in the earlier frame's robot frame) is split into
// rotate - translate - rotate (rot1 towards the direction of travel, a signed distance, rot2
// to the new heading; pure turns in place have rot1 = 0) and measured with
//  - systematic calibration errors (Borenstein & Feng's E_s, E_b, E_d): a distance scale error
//    (wheel radius), a rotation scale error (wheelbase), and a heading bias per metre driven
//    (unequal wheel radii curve a straight line);
//  - random errors whose variance grows linearly with the motion, so that the result does not
//    depend on the frame spacing: after driving L metres straight the distance error has
//    standard deviation translation_sigma * sqrt(L) and the heading error
//    heading_sigma_per_metre * sqrt(L); turning by A radians adds rotation_sigma * sqrt(|A|).
// The measured increments are composed into the odometry poses. With every knob zero
// (OdometryConfig::perfect()) odometry equals the truth up to rounding.
//
// Seeded and reproducible: each increment draws exactly one number from the generator.
#include <random>
#include <span>
#include <vector>

#include "geometry/pose2.h"

namespace echoloc {

struct OdometryConfig {
  // Random errors.
  double translation_sigma = 0.01;        // m per sqrt(m): distance error std after 1 m
  double heading_sigma_per_metre = 0.01;  // rad per sqrt(m): heading random walk while driving (0.57 deg after 1 m)
  double rotation_sigma = 0.02;           // rad per sqrt(rad): heading error std per radian turned (1.1 deg)
  // Systematic errors.
  double translation_scale = 0.005;  // measured distance = (1 + s) * true distance (0.5 %)
  double rotation_scale = 0.01;      // measured rotation = (1 + s) * true rotation (1 %: 3.6 deg per turn)
  double curvature_bias = 0.002;     // rad of heading per metre driven, signed (0.11 deg/m)
  // Where the odometry frame starts: at (0, 0, 0) (a robot does not know where it is), or at
  // the first true pose (odometry then equals the truth when noise-free).
  bool start_at_truth = false;

  // Every error zero: exact odometry.
  static OdometryConfig perfect();
};

// The measured increment for the true increment `delta` (robot frame of the earlier pose).
// Draws exactly one number from rng. Throws ConfigError on a negative sigma.
Pose2 measure_increment(const Pose2& delta, const OdometryConfig& config, std::mt19937_64& rng);

// The uncertainty this model gives a pose carried by `travelled` metres of odometry, relative
// to the pose it is carried into (one standard deviation; see docs/segments.md). A segment's
// return knows only its path length L (data/observations.h: `travelled`), not the turns, so the
// path is taken as straight. With l the distance driven from the carried frame, the heading
// error is a random walk plus the curvature bias, theta(l) = sigma_h W(l) + b l, and the
// lateral offset it makes is y(L) = int_0^L theta(l) dl, of variance sigma_h^2 L^3 / 3
// (E[W(l) W(l')] = min(l, l')) and systematic part b L^2 / 2; the distance error is
// sigma_t sqrt(L) and s L (translation_scale). The systematic errors are unknown in sign (a real
// robot's calibration is), so each counts as one more standard deviation:
//   position^2 = sigma_t^2 L + (s L)^2 + sigma_h^2 L^3 / 3 + (b L^2 / 2)^2
//   heading^2  = sigma_h^2 L + (b L)^2
// position is the sum of the along-track and lateral variances: a bound on the variance of the
// offset along any direction (a range residual is the offset along a wall's normal or the line
// to a point). With the defaults: 1.3 cm after 1 m, 7 cm after 5 m, 22 cm after 10 m, 66 cm
// after 20 m, 2.2 m after 40 m.
struct CarriedSigma {
  double position = 0.0;  // metres
  double heading = 0.0;   // radians
};
CarriedSigma carried_sigma(const OdometryConfig& config, double travelled);

// Odometry poses for the true poses: the start pose (see start_at_truth), then each frame the
// previous odometry pose composed with the measured increment. Draws truth.size() - 1 numbers.
std::vector<Pose2> integrate_odometry(std::span<const Pose2> truth, const OdometryConfig& config, std::mt19937_64& rng);

}  // namespace echoloc
