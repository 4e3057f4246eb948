#include "data/trajectory.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/errors.h"

namespace echoloc {
namespace {

void check_positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError(std::string("path: ") + name + " must be positive");
}

}  // namespace

Trajectory drive_path(std::span<const Eigen::Vector2d> waypoints, const PathConfig& config) {
  check_positive(config.spacing, "spacing");
  check_positive(config.speed, "speed");
  check_positive(config.turn_rate, "turn_rate");
  if (!(config.turn_step >= 0.0) || !std::isfinite(config.turn_step)) throw ConfigError("path: turn_step must be >= 0");
  if (waypoints.size() < 2) throw ConfigError("path: need at least two waypoints");
  for (std::size_t k = 1; k < waypoints.size(); ++k)
    if (!((waypoints[k] - waypoints[k - 1]).norm() > 1e-9))
      throw ConfigError("path: waypoints " + std::to_string(k - 1) + " and " + std::to_string(k) + " coincide");

  auto heading = [&](std::size_t k) {
    const Eigen::Vector2d d = waypoints[k + 1] - waypoints[k];
    return std::atan2(d.y(), d.x());
  };
  std::vector<Pose2> poses{{waypoints[0].x(), waypoints[0].y(), heading(0)}};
  for (std::size_t leg = 0; leg + 1 < waypoints.size(); ++leg) {
    const double h = heading(leg);
    if (leg > 0 && config.turn_step > 0.0) {  // turn in place at waypoints[leg]
      const double from = poses.back().theta, turn = wrap_angle(h - from);
      const int steps = static_cast<int>(std::ceil(std::abs(turn) / config.turn_step - 1e-9));
      for (int s = 1; s <= steps; ++s)
        poses.push_back({waypoints[leg].x(), waypoints[leg].y(), wrap_angle(from + turn * s / steps)});
    }
    const Eigen::Vector2d a = waypoints[leg], b = waypoints[leg + 1];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / config.spacing - 1e-9)));
    for (int s = 1; s <= steps; ++s) {
      const Eigen::Vector2d p = s == steps ? b : Eigen::Vector2d(a + (b - a) * (static_cast<double>(s) / steps));
      poses.push_back({p.x(), p.y(), h});
    }
  }
  Trajectory t;
  t.times = frame_times(poses, config.speed, config.turn_rate);
  t.poses = std::move(poses);
  return t;
}

std::vector<double> frame_times(std::span<const Pose2> poses, double speed, double turn_rate) {
  check_positive(speed, "speed");
  check_positive(turn_rate, "turn_rate");
  std::vector<double> t;
  t.reserve(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (k == 0) {
      t.push_back(0.0);
      continue;
    }
    const double d = std::hypot(poses[k].x - poses[k - 1].x, poses[k].y - poses[k - 1].y);
    const double a = std::abs(wrap_angle(poses[k].theta - poses[k - 1].theta));
    t.push_back(t.back() + std::max({d / speed, a / turn_rate, 1e-3}));
  }
  return t;
}

SonarLog simulate_trajectory(const Scene& scene, std::span<const Pose2> ring, const Trajectory& truth,
                             const SimulatorConfig& config, const OdometryConfig& odometry, std::mt19937_64& rng) {
  if (truth.times.size() != truth.poses.size())
    throw ConfigError("simulate_trajectory: " + std::to_string(truth.times.size()) + " times for " +
                      std::to_string(truth.poses.size()) + " poses");
  const Simulator sim(scene, config);
  SonarLog log;
  log.sensors.assign(ring.begin(), ring.end());
  log.min_range = config.model.min_range;
  log.max_range = config.model.max_range;
  log.frames.reserve(truth.poses.size());
  for (std::size_t k = 0; k < truth.poses.size(); ++k) {
    Frame f;
    f.t = truth.times[k];
    if (k == 0) {
      f.odom = odometry.start_at_truth ? truth.poses[0] : Pose2{};
    } else {
      const Pose2 delta = truth.poses[k - 1].inverse().compose(truth.poses[k]);
      f.odom = log.frames.back().odom.compose(measure_increment(delta, odometry, rng));
    }
    f.ranges = sim.scan(ring, truth.poses[k], rng);
    f.truth = truth.poses[k];
    log.frames.push_back(std::move(f));
  }
  return log;
}

SonarLog simulate_trajectory(const Scene& scene, std::span<const Pose2> ring, std::span<const Pose2> truth,
                             const SimulatorConfig& config, const OdometryConfig& odometry, std::mt19937_64& rng,
                             const PathConfig& timing) {
  Trajectory t;
  t.poses.assign(truth.begin(), truth.end());
  t.times = frame_times(truth, timing.speed, timing.turn_rate);
  return simulate_trajectory(scene, ring, t, config, odometry, rng);
}

}  // namespace echoloc
