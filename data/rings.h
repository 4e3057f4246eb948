#pragma once
// Sonar rings as data: each transducer's pose in the robot frame (x forward, y left).
#include <string>
#include <vector>

#include "geometry/pose2.h"

namespace echoloc {

// RWI B21: 24 Polaroid sonars every 15 degrees on a ring of radius 0.26 m (thesis 1.1.1).
std::vector<Pose2> ring_b21();
// Pioneer 2/3-DX: 8 front and 8 rear sonars (ARIA's p3dx parameters).
std::vector<Pose2> ring_pioneer();
// Nomad 200: 16 sonars every 22.5 degrees, radius 0.23 m.
std::vector<Pose2> ring_nomad();
// `count` sonars evenly spaced on a ring of `radius`, facing outwards, the first one forward.
std::vector<Pose2> uniform_ring(int count, double radius);

// "b21", "pioneer" or "nomad"; throws ConfigError naming the choices otherwise.
std::vector<Pose2> ring_by_name(const std::string& name);

}  // namespace echoloc
