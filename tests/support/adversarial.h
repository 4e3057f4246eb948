#pragma once
// Adversarial inputs for the bounded search (RelocationConfig::deadline_ms), shared by the
// deadline tests (tests/relocation/deadline_test.cc) and benchmarks (tests/bench): maps and
// scans chosen to make the interpretation tree as wide as possible.
#include <random>
#include <vector>

#include "data/observations.h"
#include "geometry/pose2.h"
#include "maps/feature_map.h"

namespace echoloc::testing {

// `count` walls, 0.5 to 5 m long, at uniformly random places and headings in a `size` x `size`
// square (seeded): no structure, every pair of walls a plausible pairing.
FeatureMap random_walls(int count, double size = 100.0, unsigned seed = 5000);

// `count` parallel walls `length` long, `spacing` apart (y = 0, spacing, ...): every return
// fits every wall, and a pose along the walls is unconstrained.
FeatureMap parallel_walls(int count = 200, double spacing = 0.5, double length = 20.0);

// One scan of `ring` (robot-frame sensor poses) with every return at `range` metres.
std::vector<Observation> equal_ranges(const std::vector<Pose2>& ring, double range);

// One scan of `ring` with every return drawn uniformly in [min_range, max_range] (seeded): no
// pose explains it, so nothing stops the search early.
std::vector<Observation> random_ranges(const std::vector<Pose2>& ring, double min_range, double max_range,
                                       unsigned seed);

// One scan of `ring` simulated (the ideal sonar, data/simulator.h) at a seeded random pose in
// the map's bounding box; returns are kept wherever the pose lands.
std::vector<Observation> simulated_scan(const FeatureMap& map, const std::vector<Pose2>& ring, unsigned seed);

}  // namespace echoloc::testing
