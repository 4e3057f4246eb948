#pragma once
// Euclidean distances between points and segments, and the bounding box of a sonar's annular
// sector, shared by constraints, matching, junctions, free space and the simulator.
#include <Eigen/Geometry>

namespace echoloc {

// Distance from p to the closed segment ab (a point if a == b).
double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

// Smallest distance between the closed segments ab and cd (0 if they cross).
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                        const Eigen::Vector2d& d);

// Bounding box of the annular sector {r in [r0, r1], bearing in [a0, a1]} around c (radians,
// a0 <= a1; a span of 2 pi or more is the whole disc).
Eigen::AlignedBox2d sector_box(const Eigen::Vector2d& c, double r0, double r1, double a0, double a1);
// The same, its bearings given as unit vectors u0 (at a0) and u1 (at a0 + span, span >= 0): no
// trigonometry, for callers that turn the vectors by rotation.
Eigen::AlignedBox2d sector_box(const Eigen::Vector2d& c, double r0, double r1, const Eigen::Vector2d& u0,
                               const Eigen::Vector2d& u1, double span);

}  // namespace echoloc
