#include "maps/free_space.h"

#include <algorithm>
#include <limits>
#include <numbers>

#include "geometry/distances.h"
#include "geometry/errors.h"

namespace echoloc {
namespace {

double distance_to(const Target& t, const Eigen::Vector2d& p) {
  if (t.type == TargetType::Cylinder) return (p - t.a).norm() - t.radius;
  if (t.type != TargetType::Plane) return std::numeric_limits<double>::infinity();
  return point_segment_distance(p, t.a, t.b);
}

}  // namespace

bool is_free(const FeatureMap& map, const Eigen::Vector2d& p, double clearance) {
  int crossings = 0;  // of the ray from p towards +x
  for (const Feature& f : map.features) {
    const Target& t = f.target;
    if (distance_to(t, p) < clearance) return false;
    if (t.type == TargetType::Plane && (t.a.y() > p.y()) != (t.b.y() > p.y())) {
      const double x = t.a.x() + (p.y() - t.a.y()) * (t.b.x() - t.a.x()) / (t.b.y() - t.a.y());
      if (x > p.x()) ++crossings;
    }
  }
  return crossings % 2 == 1;
}

Pose2 random_free_pose(const FeatureMap& map, std::mt19937_64& rng, double clearance, int attempts) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Feature& f : map.features) {
    lo = lo.cwiseMin(f.target.a).cwiseMin(f.target.type == TargetType::Plane ? f.target.b : f.target.a);
    hi = hi.cwiseMax(f.target.a).cwiseMax(f.target.type == TargetType::Plane ? f.target.b : f.target.a);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < attempts && !map.features.empty(); ++k) {
    const Eigen::Vector2d p = lo + (hi - lo).cwiseProduct(Eigen::Vector2d(unit(rng), unit(rng)));
    const double theta = (2.0 * unit(rng) - 1.0) * std::numbers::pi;
    if (is_free(map, p, clearance)) return {p.x(), p.y(), theta};
  }
  throw InputError("map '" + map.name + "': no free space found (the walls must form closed polygons)");
}

}  // namespace echoloc
