#pragma once
// Euclidean distances between points and segments, shared by constraints, junctions, free
// space and the simulator.
#include <Eigen/Core>

namespace echoloc {

// Distance from p to the closed segment ab (a point if a == b).
double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

// Smallest distance between the closed segments ab and cd (0 if they cross).
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                        const Eigen::Vector2d& d);

}  // namespace echoloc
