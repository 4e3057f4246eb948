#pragma once
// Simulated runs: true poses driving a polyline of waypoints, and a SonarLog of those poses
// with noisy odometry (data/odometry.h) and simulated scans (data/simulator.h).
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "data/odometry.h"
#include "data/simulator.h"
#include "data/sonar_log.h"
#include "geometry/pose2.h"
#include "geometry/scene.h"

namespace echoloc {

struct PathConfig {
  double spacing = 0.15;                               // metres: at most this far between frames on a leg
  double turn_step = 15.0 * std::numbers::pi / 180.0;  // radians: at most this much turning in place between
                                                       // frames at a waypoint; 0 = no turning frames
  double speed = 0.3;                                  // m/s along a leg (frame times)
  double turn_rate = 45.0 * std::numbers::pi / 180.0;  // rad/s turning in place (frame times)
};

// True poses with their times (seconds, increasing).
struct Trajectory {
  std::vector<Pose2> poses;
  std::vector<double> times;
};

// Drives the polyline: the first pose at waypoints[0] heading for waypoints[1]; each leg in
// equal steps of at most `spacing` (ceil(length / spacing) of them, the last exactly at the
// waypoint), heading along the leg; at each interior waypoint it turns in place to the next
// leg's heading (the shorter way round) in equal steps of at most `turn_step` (with turn_step 0
// the heading changes with the next leg's first step). Throws ConfigError with fewer than two
// waypoints, a zero-length leg, or a non-positive spacing, speed or turn rate.
Trajectory drive_path(std::span<const Eigen::Vector2d> waypoints, const PathConfig& config = {});

// Times for consecutive poses starting at 0: each step takes max(distance / speed,
// |heading change| / turn_rate), and at least 1 ms (so t strictly increases).
std::vector<double> frame_times(std::span<const Pose2> poses, double speed, double turn_rate);

// A log of the run: the ring as `sensors`, min/max range from config.model, and per frame the
// time, odometry (noisy increments integrated, see OdometryConfig), the simulated ranges at the
// true pose (with config.clutter in the world) and the truth. Per frame the generator gives the
// odometry increment's number (frames after the first) then the scan's ring.size() numbers.
SonarLog simulate_trajectory(const Scene& scene, std::span<const Pose2> ring, const Trajectory& truth,
                             const SimulatorConfig& config, const OdometryConfig& odometry, std::mt19937_64& rng);
// As above, timed by frame_times(truth, timing.speed, timing.turn_rate).
SonarLog simulate_trajectory(const Scene& scene, std::span<const Pose2> ring, std::span<const Pose2> truth,
                             const SimulatorConfig& config, const OdometryConfig& odometry, std::mt19937_64& rng,
                             const PathConfig& timing = {});

}  // namespace echoloc
