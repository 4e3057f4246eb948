#pragma once
// Simulated laser scans for tests of map extraction and the pseudo-sonar: each beam is cast
// against the walls and cylinders of a world and returns the nearest hit (plus Gaussian noise),
// or the scan's max_range for no return, as a CARMEN FLASER line would.
#include <random>
#include <vector>

#include "data/carmen.h"
#include "geometry/target.h"

namespace echoloc::testing {

struct LaserConfig {
  int beams = 181;          // from -90 to +90 degrees, 1 degree apart
  double max_range = 30.0;  // metres: no return reads as this
  double sigma = 0.0;       // metres of Gaussian range noise
};

// Distance along the ray from `origin` at `angle` to the nearest plane or cylinder of `world`,
// or a negative number if it hits nothing.
double cast_ray(const std::vector<Target>& world, const Eigen::Vector2d& origin, double angle);

LaserScan laser_scan(const std::vector<Target>& world, const Pose2& pose, const LaserConfig& config = {},
                     std::mt19937_64* rng = nullptr);

}  // namespace echoloc::testing
