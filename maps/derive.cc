#include "maps/derive.h"

#include <numbers>

#include "geometry/junction.h"

namespace echoloc {
namespace {

bool has_point(const FeatureMap& map, TargetType type, const Eigen::Vector2d& p) {
  for (const Feature& f : map.features)
    if (f.target.type == type && (f.target.a - p).norm() <= kJunctionTolerance) return true;
  return false;
}

}  // namespace

FeatureMap derive_corners_and_edges(const FeatureMap& map) {
  std::vector<Target> walls;
  for (const Feature& f : map.features)
    if (f.target.type == TargetType::Plane) walls.push_back(f.target);
  FeatureMap out = map;
  auto add = [&](TargetType type, const Eigen::Vector2d& p) {
    if (has_point(out, type, p)) return;
    out.features.push_back({type == TargetType::Corner ? Target::corner(p) : Target::edge(p), {}});
  };
  for (const Target& w : walls) {
    for (const Eigen::Vector2d& p : {w.a, w.b}) {
      if (junction_degree(p, walls) == 1) {  // the free end of a wall
        add(TargetType::Edge, p);
        continue;
      }
      for (const JunctionSector& s : junction_sectors(p, walls)) {
        if (!s.free) continue;
        if (s.span < std::numbers::pi - 1e-6) add(TargetType::Corner, p);
        if (s.span > std::numbers::pi + 1e-6) add(TargetType::Edge, p);
      }
    }
  }
  return out;
}

std::vector<Feature> polygon_walls(const std::vector<Eigen::Vector2d>& v) {
  std::vector<Feature> walls;
  for (std::size_t k = 0; k < v.size(); ++k)
    walls.push_back({Target::plane(v[k], v[(k + 1) % v.size()], FreeSide::Left), {}});
  return walls;
}

}  // namespace echoloc
