#pragma once
// The planes and cylinders of a feature map in a sparse grid (maps/segment_grid.h), for asking
// whether a point lies within some distance of one: how many laser points an extraction explains
// (maps/extract.h step 8) and how many boundary cells of a grid its map covers
// (maps/grid_extract.h step 6). Internal to maps/.
#include <cmath>

#include "geometry/distances.h"
#include "maps/feature_map.h"
#include "maps/segment_grid.h"

namespace echoloc {

class WallIndex {
 public:
  explicit WallIndex(const FeatureMap& map, double cell = 1.0) : map_(map), grid_(cell) {
    for (int i = 0; i < int(map.features.size()); ++i) {
      const Target& t = map.features[i].target;
      if (t.type == TargetType::Plane) grid_.insert_segment(i, t.a, t.b);
      if (t.type == TargetType::Cylinder)
        grid_.insert_box(i, Eigen::AlignedBox2d(t.a.array() - t.radius, t.a.array() + t.radius));
    }
  }

  // Whether p lies within `tolerance` (under the grid's cell) of a plane or a cylinder's circle.
  bool near(const Eigen::Vector2d& p, double tolerance) const {
    bool hit = false;
    grid_.visit(Eigen::AlignedBox2d(p, p), [&](int i) {
      if (hit) return;
      const Target& t = map_.features[i].target;
      const double d =
          t.type == TargetType::Plane ? point_segment_distance(p, t.a, t.b) : std::abs((p - t.a).norm() - t.radius);
      hit = d <= tolerance;
    });
    return hit;
  }

 private:
  const FeatureMap& map_;
  SegmentGrid grid_;
};

}  // namespace echoloc
