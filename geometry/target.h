#pragma once
// Sonar targets (thesis section 3.1): planes are line segments, corners and edges are points,
// cylinders are circles. Geometry only; ids, names and files belong to maps/.
#include <vector>

#include <Eigen/Core>

namespace echoloc {

enum class TargetType { Plane, Corner, Edge, Cylinder };

const char* to_string(TargetType t);

// Which faces of a plane reflect, relative to the direction a -> b.
enum class FreeSide { Both, Left, Right };

// A sector of directions seen from a point target's apex: counter-clockwise from `from` to
// `to` (unit vectors). The sector may exceed 180 degrees (the free side of a convex edge).
struct Sector {
  Eigen::Vector2d from, to;
};

struct Target {
  TargetType type = TargetType::Plane;
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  // plane: start; point: position; cylinder: centre
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  // plane: end (unused otherwise)
  double radius = 0.0;                          // cylinder radius
  FreeSide free_side = FreeSide::Both;          // planes only
  // Point targets: the sectors from which the point can be seen. Empty means "from every
  // direction" (a free-standing point). Scene derives them from the walls meeting at the point.
  std::vector<Sector> wedge;

  static Target plane(Eigen::Vector2d a, Eigen::Vector2d b, FreeSide side = FreeSide::Both);
  static Target corner(Eigen::Vector2d p);
  static Target edge(Eigen::Vector2d p);
  static Target cylinder(Eigen::Vector2d c, double r);

  bool is_point() const { return type == TargetType::Corner || type == TargetType::Edge; }
  bool occludes() const { return type == TargetType::Plane || type == TargetType::Cylinder; }
};

}  // namespace echoloc
