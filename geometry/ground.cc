#include "geometry/ground.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "geometry/cell_walk.h"
#include "geometry/errors.h"

namespace echoloc {
Ground::Ground(const Pose2& origin, double cell, int width, int height, std::vector<GroundCell> cells)
    : origin_(origin), cell_(cell), width_(width), height_(height), cells_(std::move(cells)) {
  if (!(cell > 0.0) || !std::isfinite(cell)) throw ConfigError("ground: cell must be positive and finite");
  if (!origin.finite()) throw ConfigError("ground: origin must be finite");
  if (width < 0 || height < 0) throw ConfigError("ground: negative size");
  if (cells_.size() != std::size_t(width) * std::size_t(height))
    throw ConfigError("ground: " + std::to_string(cells_.size()) + " cells for a " + std::to_string(width) + " x " +
                      std::to_string(height) + " raster");
  held_.resize(cells_.size());
  for (std::size_t k = 0; k < cells_.size(); ++k) held_[k] = cells_[k] == GroundCell::Free ? 1 : 0;
}

bool Ground::cell_of(const Eigen::Vector2d& p, int& i, int& j) const {
  const Eigen::Vector2d q = local(p);
  if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.x() < width_ && q.y() < height_)) return false;  // NaN too
  i = static_cast<int>(q.x());
  j = static_cast<int>(q.y());
  return true;
}

bool Ground::holds(const Eigen::Vector2d& p) const {
  if (empty()) return true;
  int i = 0, j = 0;
  return cell_of(p, i, j) && held_[std::size_t(j) * width_ + i] != 0;
}

GroundCell Ground::at(const Eigen::Vector2d& p) const {
  if (empty()) return GroundCell::Free;
  int i = 0, j = 0;
  return cell_of(p, i, j) ? state(i, j) : GroundCell::Unknown;
}

bool Ground::crosses_wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  if (empty()) return false;
  // Walls lie inside the raster: the segment is clipped to it first (Liang and Barsky), so a
  // far or non-finite end costs nothing and casts nothing out of range.
  const Eigen::Vector2d p = local(a), d = local(b) - p;
  double t0 = 0.0, t1 = 1.0;
  const double lo[2] = {0.0, 0.0}, hi[2] = {double(width_), double(height_)};
  for (int k = 0; k < 2; ++k) {
    if (!std::isfinite(p[k]) || !std::isfinite(d[k])) return false;
    if (d[k] == 0.0) {
      if (p[k] < lo[k] || p[k] >= hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return false;
  // Just inside the raster at either end (a clipped end lies on its boundary).
  const auto inside = [&](const Eigen::Vector2d& q) -> Eigen::Vector2d {
    return {std::clamp(q.x(), 0.0, width_ - 1e-9), std::clamp(q.y(), 0.0, height_ - 1e-9)};
  };
  return !walk_cells(inside(p + t0 * d), inside(p + t1 * d), [&](int i, int j) { return state(i, j) != GroundCell::Occupied; });
}

std::size_t Ground::free_cells() const {
  return std::size_t(std::count(cells_.begin(), cells_.end(), GroundCell::Free));
}

Eigen::Vector2d Ground::centre(int i, int j) const { return origin_.transform(cell_ * Eigen::Vector2d(i + 0.5, j + 0.5)); }

Ground Ground::grown(double margin) const {
  if (!(margin >= 0.0) || !std::isfinite(margin)) throw ConfigError("ground: margin must be non-negative and finite");
  if (empty()) return *this;
  // Chamfer distances in thirds of a cell: 3 along an axis, 4 along a diagonal.
  const int w = width_, h = height_;
  constexpr int kFar = std::numeric_limits<int>::max() / 2;
  std::vector<int> d(cells_.size(), kFar);
  for (std::size_t k = 0; k < cells_.size(); ++k)
    if (cells_[k] == GroundCell::Free) d[k] = 0;
  auto at = [&](int i, int j) -> int& { return d[std::size_t(j) * w + i]; };
  auto relax = [&](int i, int j, int di, int dj, int step) {
    const int a = i + di, b = j + dj;
    if (a >= 0 && b >= 0 && a < w && b < h) at(i, j) = std::min(at(i, j), at(a, b) + step);
  };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) relax(i, j, -1, 0, 3), relax(i, j, 0, -1, 3), relax(i, j, -1, -1, 4), relax(i, j, 1, -1, 4);
  for (int j = h - 1; j >= 0; --j)
    for (int i = w - 1; i >= 0; --i) relax(i, j, 1, 0, 3), relax(i, j, 0, 1, 3), relax(i, j, 1, 1, 4), relax(i, j, -1, 1, 4);
  const double limit = 3.0 * margin / cell_;
  Ground out = *this;
  for (std::size_t k = 0; k < d.size(); ++k) out.held_[k] = d[k] <= limit ? 1 : 0;
  return out;
}

Ground Ground::moved(const Pose2& pose, double scale) const {
  if (!(scale > 0.0) || !std::isfinite(scale)) throw ConfigError("ground: scale must be positive and finite");
  if (empty()) return *this;
  Ground out = *this;
  const Eigen::Vector2d o = pose.transform(scale * origin_.translation());
  out.origin_ = {o.x(), o.y(), wrap_angle(pose.theta + origin_.theta)};
  out.cell_ = scale * cell_;
  return out;
}

}  // namespace echoloc
