#include "maps/free_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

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

bool walls_closed(const FeatureMap& map, double tolerance) {
  struct End {
    Eigen::Vector2d p;
    std::size_t wall;
  };
  std::vector<End> ends;
  for (std::size_t k = 0; k < map.features.size(); ++k)
    if (map.features[k].target.type == TargetType::Plane) {
      ends.push_back({map.features[k].target.a, k});
      ends.push_back({map.features[k].target.b, k});
    }
  if (ends.empty()) return false;
  std::sort(ends.begin(), ends.end(), [](const End& a, const End& b) { return a.p.x() < b.p.x(); });
  for (std::size_t i = 0; i < ends.size(); ++i) {
    bool met = false;
    for (std::size_t j = i; j-- > 0 && ends[i].p.x() - ends[j].p.x() <= tolerance && !met;)
      met = ends[j].wall != ends[i].wall && (ends[j].p - ends[i].p).norm() <= tolerance;
    for (std::size_t j = i + 1; j < ends.size() && ends[j].p.x() - ends[i].p.x() <= tolerance && !met; ++j)
      met = ends[j].wall != ends[i].wall && (ends[j].p - ends[i].p).norm() <= tolerance;
    if (!met) return false;
  }
  return true;
}

FreeGrid free_grid(const FeatureMap& map, const Eigen::AlignedBox2d& box, double cell, double clearance, bool inside,
                   std::size_t max_cells) {
  if (!(cell > 0.0) || !(clearance >= 0.0) || box.isEmpty())
    throw ConfigError("free_grid: need cell > 0, clearance >= 0 and a box");
  FreeGrid g;
  g.origin = box.min();
  g.cell = cell;
  g.nx = std::max(1, static_cast<int>(std::ceil(box.sizes().x() / cell)));
  g.ny = std::max(1, static_cast<int>(std::ceil(box.sizes().y() / cell)));
  if (double(g.nx) * g.ny > double(max_cells))
    throw ConfigError("free_grid: " + std::to_string(g.nx) + " x " + std::to_string(g.ny) + " cells exceed the limit");
  g.free.assign(std::size_t(g.nx) * g.ny, inside ? 0 : 1);
  // Parity: a centre is inside when the ray towards +x crosses the walls an odd number of times.
  std::vector<double> xs;
  for (int j = 0; j < g.ny && inside; ++j) {
    const double y = g.centre(0, j).y();
    xs.clear();
    for (const Feature& f : map.features) {
      const Target& t = f.target;
      if (t.type == TargetType::Plane && (t.a.y() > y) != (t.b.y() > y))
        xs.push_back(t.a.x() + (y - t.a.y()) * (t.b.x() - t.a.x()) / (t.b.y() - t.a.y()));
    }
    std::sort(xs.begin(), xs.end());
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.centre(i, j).x();
      const auto right = xs.end() - std::upper_bound(xs.begin(), xs.end(), x);
      g.free[std::size_t(j) * g.nx + i] = right % 2 == 1;
    }
  }
  // Clearance: each wall or cylinder blocks the centres closer than `clearance`.
  for (const Feature& f : map.features) {
    const Target& t = f.target;
    if (!t.occludes()) continue;
    Eigen::AlignedBox2d near(t.a);
    near.extend(t.type == TargetType::Plane ? t.b : t.a);
    const double reach = clearance + (t.type == TargetType::Cylinder ? t.radius : 0.0);
    near.min().array() -= reach;
    near.max().array() += reach;
    const int i0 = std::max(0, int(std::floor((near.min().x() - g.origin.x()) / cell - 0.5)));
    const int i1 = std::min(g.nx - 1, int(std::ceil((near.max().x() - g.origin.x()) / cell - 0.5)));
    const int j0 = std::max(0, int(std::floor((near.min().y() - g.origin.y()) / cell - 0.5)));
    const int j1 = std::min(g.ny - 1, int(std::ceil((near.max().y() - g.origin.y()) / cell - 0.5)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (distance_to(t, g.centre(i, j)) < clearance) g.free[std::size_t(j) * g.nx + i] = 0;
  }
  return g;
}

}  // namespace echoloc
