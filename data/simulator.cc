#include "data/simulator.h"

#include <algorithm>
#include <cmath>

namespace echoloc {

std::optional<Prediction> first_echo(const Scene& scene, const Pose2& sensor, const SonarModel& model) {
  // Every reflection point the sensor can hear lies within max_range inside its cone.
  Eigen::AlignedBox2d box(sensor.translation());
  for (double a : {-0.5 * model.beta, 0.0, 0.5 * model.beta})
    box.extend(sensor.translation() + model.max_range * Eigen::Vector2d(std::cos(sensor.theta + a), std::sin(sensor.theta + a)));
  std::vector<int> near;
  scene.query(box, near);
  std::optional<Prediction> best;
  for (int t : near) {
    const Prediction p = scene.predict(sensor, t, model);
    if (p.visible() && (!best || p.range < best->range)) best = p;
  }
  return best;
}

std::vector<std::optional<double>> simulate_scan(const Scene& scene, std::span<const Pose2> ring,
                                                 const Pose2& robot, const SimulatorConfig& config,
                                                 std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, config.range_sigma);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::optional<double>> ranges;
  for (const Pose2& mount : ring) {
    const std::optional<Prediction> echo = first_echo(scene, robot.compose(mount), config.model);
    // Draw both numbers for every sensor so one sensor's outcome never shifts the others'.
    const double n = noise(rng), u = unit(rng);
    if (!echo || u < config.dropout) {
      ranges.emplace_back();
      continue;
    }
    ranges.emplace_back(std::clamp(echo->range + n, config.model.min_range, config.model.max_range));
  }
  return ranges;
}

}  // namespace echoloc
