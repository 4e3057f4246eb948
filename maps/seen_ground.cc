#include "maps/seen_ground.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/cell_walk.h"
#include "geometry/errors.h"

namespace echoloc {

Ground seen_ground(std::span<const ScanPoints> scans, const SeenGroundConfig& c) {
  if (!(c.cell > 0.0) || !std::isfinite(c.cell)) throw ConfigError("seen ground: cell must be positive");
  if (!(c.margin >= 0.0) || !std::isfinite(c.margin)) throw ConfigError("seen ground: margin must be >= 0");
  Eigen::AlignedBox2d box;
  for (const ScanPoints& s : scans)
    for (std::size_t i = 0; i < s.points.size(); ++i) box.extend(s.points[i]).extend(s.origin(i));
  if (box.isEmpty()) return {};
  box.min().array() -= c.margin;
  box.max().array() += c.margin;
  double cell = c.cell;
  const double area = box.sizes().prod();
  if (area / (cell * cell) > double(c.max_cells)) cell = std::sqrt(area / double(c.max_cells)) * 1.001;
  const int w = std::max(1, int(std::ceil(box.sizes().x() / cell))), h = std::max(1, int(std::ceil(box.sizes().y() / cell)));
  std::vector<std::uint32_t> hits(std::size_t(w) * h, 0), passes(std::size_t(w) * h, 0);
  const auto index = [&](int i, int j) { return std::size_t(j) * w + i; };
  for (const ScanPoints& s : scans)
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      const Eigen::Vector2d p = (s.origin(k) - box.min()) / cell, q = (s.points[k] - box.min()) / cell;
      const int i1 = std::clamp(int(q.x()), 0, w - 1), j1 = std::clamp(int(q.y()), 0, h - 1);
      walk_cells(p, q, [&](int i, int j) {
        if (i != i1 || j != j1) ++passes[index(std::clamp(i, 0, w - 1), std::clamp(j, 0, h - 1))];
        return true;
      });
      ++hits[index(i1, j1)];
    }
  std::vector<GroundCell> cells(hits.size(), GroundCell::Unknown);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (hits[k] > 0 && hits[k] >= passes[k]) cells[k] = GroundCell::Occupied;
    else if (passes[k] > 0) cells[k] = GroundCell::Free;
  }
  return Ground(Pose2{box.min().x(), box.min().y(), 0.0}, cell, w, h, std::move(cells));
}

}  // namespace echoloc
