#include "geometry/ground.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "geometry/errors.h"

namespace echoloc {

Ground::Ground(const Pose2& origin, double cell, int width, int height, std::vector<std::uint8_t> free)
    : origin_(origin), cell_(cell), width_(width), height_(height), free_(std::move(free)) {
  if (!(cell > 0.0) || !std::isfinite(cell)) throw ConfigError("ground: cell must be positive and finite");
  if (!origin.finite()) throw ConfigError("ground: origin must be finite");
  if (width < 0 || height < 0) throw ConfigError("ground: negative size");
  if (free_.size() != std::size_t(width) * std::size_t(height))
    throw ConfigError("ground: " + std::to_string(free_.size()) + " cells for a " + std::to_string(width) + " x " +
                      std::to_string(height) + " raster");
}

bool Ground::holds(const Eigen::Vector2d& p) const {
  if (empty()) return true;
  const Eigen::Vector2d q = origin_.inverse_transform(p) / cell_;
  if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.x() < width_ && q.y() < height_)) return false;
  return free(static_cast<int>(q.x()), static_cast<int>(q.y()));
}

std::size_t Ground::free_cells() const { return std::size_t(std::count(free_.begin(), free_.end(), std::uint8_t{1})); }

Eigen::Vector2d Ground::centre(int i, int j) const { return origin_.transform(cell_ * Eigen::Vector2d(i + 0.5, j + 0.5)); }

Ground Ground::grown(double margin) const {
  if (!(margin >= 0.0) || !std::isfinite(margin)) throw ConfigError("ground: margin must be non-negative and finite");
  if (empty() || margin == 0.0) return *this;
  // Chamfer distances in thirds of a cell: 3 along an axis, 4 along a diagonal.
  const int pad = static_cast<int>(std::ceil(margin / cell_));
  const int w = width_ + 2 * pad, h = height_ + 2 * pad;
  constexpr int kFar = std::numeric_limits<int>::max() / 2;
  std::vector<int> d(std::size_t(w) * h, kFar);
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i)
      if (free(i, j)) d[std::size_t(j + pad) * w + i + pad] = 0;
  auto at = [&](int i, int j) -> int& { return d[std::size_t(j) * w + i]; };
  auto relax = [&](int i, int j, int di, int dj, int step) {
    const int a = i + di, b = j + dj;
    if (a >= 0 && b >= 0 && a < w && b < h) at(i, j) = std::min(at(i, j), at(a, b) + step);
  };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      relax(i, j, -1, 0, 3), relax(i, j, 0, -1, 3), relax(i, j, -1, -1, 4), relax(i, j, 1, -1, 4);
    }
  for (int j = h - 1; j >= 0; --j)
    for (int i = w - 1; i >= 0; --i) {
      relax(i, j, 1, 0, 3), relax(i, j, 0, 1, 3), relax(i, j, 1, 1, 4), relax(i, j, -1, 1, 4);
    }
  const double limit = 3.0 * margin / cell_;
  std::vector<std::uint8_t> out(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) out[k] = d[k] <= limit ? 1 : 0;
  const Pose2 corner = origin_.compose(Pose2{-pad * cell_, -pad * cell_, 0.0});
  return Ground(corner, cell_, w, h, std::move(out));
}

Ground Ground::moved(const Pose2& pose, double scale) const {
  if (!(scale > 0.0) || !std::isfinite(scale)) throw ConfigError("ground: scale must be positive and finite");
  if (empty()) return *this;
  const Eigen::Vector2d o = pose.transform(scale * origin_.translation());
  return Ground(Pose2{o.x(), o.y(), wrap_angle(pose.theta + origin_.theta)}, scale * cell_, width_, height_, free_);
}

}  // namespace echoloc
