#pragma once
// A sparse uniform grid of ids over the plane, for finding the walls and pillars near a point
// or a box while a map is being extracted (maps/extract.h). A segment is registered in every
// cell it passes through (sampled at a quarter cell), a circle in the cells of its box; queries
// visit the ids of the cells a box overlaps, possibly more than once.
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

namespace echoloc {

class SegmentGrid {
 public:
  explicit SegmentGrid(double cell) : cell_(cell) {}

  void insert_segment(int id, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int steps = 1 + static_cast<int>(std::ceil(4.0 * (b - a).norm() / cell_));
    std::int64_t previous = 0;
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (double(k) / steps);
      const std::int64_t key = key_of(index(p.x()), index(p.y()));
      if (k > 0 && key == previous) continue;
      cells_[key].push_back(id);
      previous = key;
    }
  }

  void insert_box(int id, const Eigen::AlignedBox2d& box) {
    for (int i = index(box.min().x()); i <= index(box.max().x()); ++i)
      for (int j = index(box.min().y()); j <= index(box.max().y()); ++j) cells_[key_of(i, j)].push_back(id);
  }

  // Calls f(id) for the ids registered in the cells overlapping `box` grown by one cell.
  template <class F>
  void visit(const Eigen::AlignedBox2d& box, F&& f) const {
    for (int i = index(box.min().x()) - 1; i <= index(box.max().x()) + 1; ++i)
      for (int j = index(box.min().y()) - 1; j <= index(box.max().y()) + 1; ++j)
        if (auto it = cells_.find(key_of(i, j)); it != cells_.end())
          for (int id : it->second) f(id);
  }

 private:
  int index(double v) const { return static_cast<int>(std::floor(v / cell_)); }
  static std::int64_t key_of(int i, int j) { return (std::int64_t(i) << 32) ^ std::uint32_t(j); }

  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

}  // namespace echoloc
