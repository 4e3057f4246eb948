#include "support/adversarial.h"

#include <numbers>

#include "data/simulator.h"

namespace echoloc::testing {

FeatureMap random_walls(int count, double size, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> where(0.0, size), heading(-std::numbers::pi, std::numbers::pi),
      length(0.5, 5.0);
  FeatureMap map;
  map.name = std::to_string(count) + " random walls";
  for (int k = 0; k < count; ++k) {
    Target& t = map.features.emplace_back().target;
    t.type = TargetType::Plane;
    t.a = {where(rng), where(rng)};
    const double theta = heading(rng), l = length(rng);
    t.b = t.a + l * Eigen::Vector2d(std::cos(theta), std::sin(theta));
  }
  return map;
}

FeatureMap parallel_walls(int count, double spacing, double length) {
  FeatureMap map;
  map.name = std::to_string(count) + " parallel walls";
  for (int k = 0; k < count; ++k) {
    Target& t = map.features.emplace_back().target;
    t.type = TargetType::Plane;
    t.a = {0.0, k * spacing};
    t.b = {length, k * spacing};
  }
  return map;
}

std::vector<Observation> equal_ranges(const std::vector<Pose2>& ring, double range) {
  std::vector<Observation> obs;
  for (std::size_t i = 0; i < ring.size(); ++i) obs.push_back({ring[i], range, 0, static_cast<int>(i), 0.0});
  return obs;
}

std::vector<Observation> random_ranges(const std::vector<Pose2>& ring, double min_range, double max_range,
                                       unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> range(min_range, max_range);
  std::vector<Observation> obs;
  for (std::size_t i = 0; i < ring.size(); ++i) obs.push_back({ring[i], range(rng), 0, static_cast<int>(i), 0.0});
  return obs;
}

std::vector<Observation> simulated_scan(const FeatureMap& map, const std::vector<Pose2>& ring, unsigned seed) {
  const Scene scene = make_scene(map);
  std::mt19937_64 rng(seed);
  const Eigen::AlignedBox2d box = scene.bounds();
  std::uniform_real_distribution<double> x(box.min().x(), box.max().x()), y(box.min().y(), box.max().y()),
      heading(-std::numbers::pi, std::numbers::pi);
  const Pose2 robot{x(rng), y(rng), heading(rng)};
  const auto ranges = simulate_scan(scene, ring, robot, SimulatorConfig{}, rng);
  std::vector<Observation> obs;
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ranges[i]) obs.push_back({ring[i], *ranges[i], 0, static_cast<int>(i), 0.0});
  return obs;
}

}  // namespace echoloc::testing
