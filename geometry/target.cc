#include "geometry/target.h"

namespace echoloc {

const char* to_string(TargetType t) {
  switch (t) {
    case TargetType::Plane:
      return "plane";
    case TargetType::Corner:
      return "corner";
    case TargetType::Edge:
      return "edge";
    case TargetType::Cylinder:
      return "cylinder";
  }
  return "?";
}

Target Target::plane(Eigen::Vector2d a, Eigen::Vector2d b, FreeSide side) {
  Target t;
  t.type = TargetType::Plane;
  t.a = a;
  t.b = b;
  t.free_side = side;
  return t;
}

Target Target::corner(Eigen::Vector2d p) {
  Target t;
  t.type = TargetType::Corner;
  t.a = p;
  return t;
}

Target Target::edge(Eigen::Vector2d p) {
  Target t;
  t.type = TargetType::Edge;
  t.a = p;
  return t;
}

Target Target::cylinder(Eigen::Vector2d c, double r) {
  Target t;
  t.type = TargetType::Cylinder;
  t.a = c;
  t.radius = r;
  return t;
}

}  // namespace echoloc
