#pragma once
// Simulated sonar scans from the same measurement model relocation uses (geometry/): each
// sensor hears the first echo, i.e. the nearest target visible to it (free side, cone Eq. 3.2,
// range limits, occlusion), with Gaussian range noise and random drop-outs. Seeded and
// reproducible: all randomness comes from the generator passed in.
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "geometry/pose2.h"
#include "geometry/scene.h"
#include "geometry/sonar_model.h"

namespace echoloc {

struct SimulatorConfig {
  SonarModel model{.beta = 30.0 * std::numbers::pi / 180.0, .min_range = 0.15, .max_range = 10.0};
  double range_sigma = 0.01;  // metres, standard deviation of the added range noise
  double dropout = 0.05;      // probability that an echo that should be heard is missed
};

// The nearest visible target's prediction for one sensor, if any.
std::optional<Prediction> first_echo(const Scene& scene, const Pose2& sensor, const SonarModel& model);

// One scan: ranges[i] for sensor i of `ring` (robot-frame poses), robot at `robot`.
std::vector<std::optional<double>> simulate_scan(const Scene& scene, std::span<const Pose2> ring,
                                                 const Pose2& robot, const SimulatorConfig& config,
                                                 std::mt19937_64& rng);

}  // namespace echoloc
