#pragma once
// Where the robot can stand: the map's free space as a raster of cells (free or not), carried
// with a map that knows it (an occupancy grid's free cells, `echoloc map extract --grid`). A
// pose whose position is off this ground is impossible (inside a wall, outside the building) or
// on ground the map never saw; the search prunes such trial poses in step 2 (relocation/
// matching.h), the tracker drops hypotheses that drive off it, and the MCL baseline draws its
// uniform start from it. An empty Ground (a map without free space) holds every point.
//
// Cell (i, j) is the square [i, i + 1) x [j, j + 1) times `cell` in the raster's frame, whose
// pose in the map frame is `origin` (as an occupancy grid's; yaw allowed), row-major from the
// bottom row up. `grown(margin)` marks every cell within `margin` of a free cell free too: the
// tolerance a trial pose needs (it is computed from two returns before any refinement, and a
// robot's centre stands near walls the grid draws a cell thick).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose2.h"

namespace echoloc {

class Ground {
 public:
  Ground() = default;
  // Throws ConfigError for a non-positive or non-finite cell, a non-finite origin, negative
  // sizes, or `free` not of width * height entries.
  Ground(const Pose2& origin, double cell, int width, int height, std::vector<std::uint8_t> free);

  bool empty() const { return width_ == 0 || height_ == 0; }
  // True for an empty Ground; otherwise true if p (map frame) lies in a free cell.
  bool holds(const Eigen::Vector2d& p) const;

  const Pose2& origin() const { return origin_; }
  double cell() const { return cell_; }
  int width() const { return width_; }
  int height() const { return height_; }
  bool free(int i, int j) const {
    return i >= 0 && j >= 0 && i < width_ && j < height_ && free_[std::size_t(j) * width_ + i] != 0;
  }
  std::size_t free_cells() const;
  // The centre of cell (i, j) in the map frame.
  Eigen::Vector2d centre(int i, int j) const;

  // Every cell whose centre lies within `margin` of a free cell's centre made free (a two-pass
  // 3-4 chamfer distance, within 6 % of the Euclidean distance; margin 0 returns a copy). The
  // raster grows by the margin on every side, so points just outside it are held too. Throws
  // ConfigError for a negative or non-finite margin.
  Ground grown(double margin) const;

  // The same ground in another frame: every point p goes to pose.transform(scale * p) (a map
  // moved by an alignment's pose, its cells rescaled). Throws ConfigError unless scale > 0.
  Ground moved(const Pose2& pose, double scale = 1.0) const;

 private:
  Pose2 origin_;
  double cell_ = 1.0;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> free_;  // 1 = free
};

}  // namespace echoloc
