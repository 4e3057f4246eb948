#include "geometry/sonar_model.h"

#include <cmath>

#include "geometry/predicates.h"

namespace echoloc {
namespace {

using detail::orientation;

// Is the direction from apex p towards s strictly inside the counter-clockwise sector?
bool in_sector(const Eigen::Vector2d& p, const Sector& sec, const Eigen::Vector2d& s) {
  const int turn = orientation(Eigen::Vector2d::Zero(), sec.from, sec.to);
  const int of = orientation(p, p + sec.from, s), ot = orientation(p, p + sec.to, s);
  if (turn > 0) return of > 0 && ot < 0;             // under 180 degrees
  if (turn < 0) return !(ot >= 0 && of <= 0);        // over 180: not in the complement
  if (sec.from.dot(sec.to) < 0.0) return of > 0;     // exactly 180: a half-plane
  return !(of == 0 && (s - p).dot(sec.from) > 0.0);  // 360: all but the ray itself
}

bool in_wedge(const Target& t, const Eigen::Vector2d& s) {
  if (t.wedge.empty()) return true;
  for (const Sector& sec : t.wedge)
    if (in_sector(t.a, sec, s)) return true;
  return false;
}

}  // namespace

const char* to_string(Visibility v) {
  switch (v) {
    case Visibility::Visible:
      return "visible";
    case Visibility::WrongSide:
      return "wrong side";
    case Visibility::OffSegment:
      return "off segment";
    case Visibility::InsideTarget:
      return "inside target";
    case Visibility::OutOfCone:
      return "out of cone";
    case Visibility::OutOfRange:
      return "out of range";
    case Visibility::Occluded:
      return "occluded";
  }
  return "?";
}

bool in_cone(double theta_s, double theta_t, double beta) {
  return std::abs(wrap_angle(theta_s - theta_t)) <= 0.5 * beta;  // Eq. 3.2
}

Prediction target_geometry(const Eigen::Vector2d& s, const Target& t) {
  Prediction p = reflection(s, t);
  if (p.visible()) p.theta_t = std::atan2(p.point.y() - s.y(), p.point.x() - s.x());
  return p;
}

Prediction reflection(const Eigen::Vector2d& s, const Target& t) {
  Prediction p;
  switch (t.type) {
    case TargetType::Plane: {
      // Specular: the echo comes from the foot of the perpendicular, on a reflecting face.
      const int side = orientation(t.a, t.b, s);
      if (side == 0 || (t.free_side == FreeSide::Left && side < 0) || (t.free_side == FreeSide::Right && side > 0)) {
        p.visibility = Visibility::WrongSide;
        return p;
      }
      const Eigen::Vector2d ab = t.b - t.a;
      const double u = (s - t.a).dot(ab) / ab.squaredNorm();
      p.point = t.a + u * ab;
      if (u < 0.0 || u > 1.0) p.visibility = Visibility::OffSegment;
      break;
    }
    case TargetType::Corner:
    case TargetType::Edge:
      p.point = t.a;
      if (!in_wedge(t, s)) p.visibility = Visibility::WrongSide;
      break;
    case TargetType::Cylinder: {
      const Eigen::Vector2d d = s - t.a;
      const double n = d.norm();
      if (n <= t.radius) {
        p.visibility = Visibility::InsideTarget;
        return p;
      }
      p.point = t.a + t.radius / n * d;
      break;
    }
  }
  p.range = (p.point - s).norm();
  return p;
}

}  // namespace echoloc
