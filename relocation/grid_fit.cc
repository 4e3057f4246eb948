#include "relocation/grid_fit.h"

#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "geometry/errors.h"

namespace echoloc {
namespace {

// For every cell, the index of the nearest occupied cell within `radius` cells (4-connected
// brushfire from all occupied cells at once, which is near enough to Euclidean at this reach);
// -1 beyond.
std::vector<int> nearest_occupied(const OccupancyGrid& grid, int radius) {
  const int w = grid.width, h = grid.height;
  std::vector<int> nearest(grid.cells.size(), -1);
  std::vector<std::uint16_t> depth(grid.cells.size(), 0);
  std::deque<int> queue;
  for (int k = 0; k < int(grid.cells.size()); ++k)
    if (grid.cells[k] == Cell::Occupied) nearest[k] = k, queue.push_back(k);
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop_front();
    if (depth[k] >= radius) continue;
    const int i = k % w, j = k / w;
    const int next[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
    for (const auto& n : next) {
      if (n[0] < 0 || n[1] < 0 || n[0] >= w || n[1] >= h) continue;
      const int m = n[1] * w + n[0];
      if (nearest[m] >= 0) continue;
      nearest[m] = nearest[k];
      depth[m] = std::uint16_t(depth[k] + 1);
      queue.push_back(m);
    }
  }
  return nearest;
}

}  // namespace

void GridFitConfig::validate() const {
  if (!(min_distance > 0.0 && max_distance >= min_distance))
    throw ConfigError("grid fit: 0 < min_distance <= max_distance required");
  if (rounds < 1) throw ConfigError("grid fit: rounds must be >= 1");
}

GridFit fit_grid(const OccupancyGrid& grid, std::span<const Eigen::Vector2d> points, const Pose2& initial,
                 const GridFitConfig& c) {
  c.validate();
  const int radius = int(std::ceil(c.max_distance / grid.resolution)) + 1;
  const std::vector<int> nearest = nearest_occupied(grid, radius);
  GridFit fit;
  fit.pose = initial;
  fit.points = points.size();
  for (int round = 0; round < c.rounds; ++round) {
    const double reach = std::max(
        c.min_distance, c.max_distance - (c.max_distance - c.min_distance) * round / std::max(1, c.rounds / 2));
    // The grid's frame: q = s R c + t, so c = R^T (q - t) / s.
    const Eigen::Rotation2Dd rot(fit.pose.theta);
    const Eigen::Vector2d t(fit.pose.x, fit.pose.y);
    std::vector<Eigen::Vector2d> from, to;
    for (const Eigen::Vector2d& q : points) {
      const Eigen::Vector2d g = rot.inverse() * (q - t) / fit.scale;  // grid frame (map frame of the grid)
      const Eigen::Vector2d cell = grid.origin.inverse_transform(g) / grid.resolution;
      const int i = int(std::floor(cell.x())), j = int(std::floor(cell.y()));
      if (!grid.inside(i, j)) continue;
      const int k = nearest[std::size_t(j) * grid.width + i];
      if (k < 0) continue;
      const Eigen::Vector2d centre = grid.centre(k % grid.width, k / grid.width);
      if ((fit.scale * (rot * centre) + t - q).norm() > reach) continue;
      from.push_back(centre);
      to.push_back(q);
    }
    if (from.size() < 3)
      throw InputError("grid fit: " + std::to_string(from.size()) + " of " + std::to_string(points.size()) +
                       " points lie within " + std::to_string(reach) + " m of an occupied cell");
    // Umeyama: centroids, cross-covariance, rotation from its SVD, scale from the variances.
    Eigen::Vector2d mf = Eigen::Vector2d::Zero(), mt = Eigen::Vector2d::Zero();
    for (std::size_t n = 0; n < from.size(); ++n) mf += from[n], mt += to[n];
    mf /= double(from.size());
    mt /= double(to.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    double var = 0.0;
    for (std::size_t n = 0; n < from.size(); ++n) {
      cov += (to[n] - mt) * (from[n] - mf).transpose();
      var += (from[n] - mf).squaredNorm();
    }
    const double angle = std::atan2(cov(1, 0) - cov(0, 1), cov(0, 0) + cov(1, 1));
    const Eigen::Rotation2Dd r(angle);
    const double s = c.fit_scale ? (r.toRotationMatrix().transpose() * cov).trace() / var : 1.0;
    const Eigen::Vector2d tt = mt - s * (r * mf);
    double sum = 0.0;
    for (std::size_t n = 0; n < from.size(); ++n) sum += (s * (r * from[n]) + tt - to[n]).squaredNorm();
    const double moved =
        (tt - t).norm() + std::abs(wrap_angle(angle - fit.pose.theta)) * 10.0 + std::abs(s - fit.scale) * 10.0;
    fit.pose = {tt.x(), tt.y(), wrap_angle(angle)};
    fit.scale = s;
    fit.rms = std::sqrt(sum / double(from.size()));
    fit.pairs = from.size();
    fit.rounds = round + 1;
    if (reach <= c.min_distance && moved < 1e-3) break;
  }
  return fit;
}

}  // namespace echoloc
