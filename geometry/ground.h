#pragma once
// Where the robot can stand: the map's free space as a raster of cells, each free, occupied or
// unknown, carried with a map that knows it (an occupancy grid's cells, `echoloc map extract
// --grid`).
//
//  - A pose on free ground (a free cell, or within the margin of one: grown()) is a place the
//    robot can be. The search prunes trial poses off it in step 2 (relocation/matching.h).
//  - A pose reached from free ground through an occupied cell went through a wall: the tracker
//    drops such a hypothesis (pipeline/track.h).
//  - A pose reached without crossing one, on unknown cells, is on ground the map never saw:
//    the map can neither confirm nor refute it, so the tracker keeps it without evidence.
//  - The MCL baseline draws its uniform start from the free cells.
// An empty Ground (a map without free space) holds every point.
//
// Cell (i, j) is the square [i, i + 1) x [j, j + 1) times `cell` in the raster's frame, whose
// pose in the map frame is `origin` (as an occupancy grid's; yaw allowed), row-major from the
// bottom row up; points outside the raster are unknown.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose2.h"

namespace echoloc {

enum class GroundCell : std::uint8_t { Unknown = 0, Free = 1, Occupied = 2 };

class Ground {
 public:
  Ground() = default;
  // Throws ConfigError for a non-positive or non-finite cell, a non-finite origin, negative
  // sizes, or `cells` not of width * height entries.
  Ground(const Pose2& origin, double cell, int width, int height, std::vector<GroundCell> cells);

  bool empty() const { return width_ == 0 || height_ == 0; }
  // True for an empty Ground; otherwise true if p (map frame) lies in a free cell, or within
  // the margin of one once grown().
  bool holds(const Eigen::Vector2d& p) const;
  // The cell p lies in (Unknown outside the raster; Free everywhere for an empty Ground).
  GroundCell at(const Eigen::Vector2d& p) const;
  // True if the segment a -> b enters an occupied cell (b's own cell included; false for an
  // empty Ground): a grid walk (Amanatides and Woo) over the cells it crosses.
  bool crosses_wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  const Pose2& origin() const { return origin_; }
  double cell() const { return cell_; }
  int width() const { return width_; }
  int height() const { return height_; }
  GroundCell state(int i, int j) const {
    return i >= 0 && j >= 0 && i < width_ && j < height_ ? cells_[std::size_t(j) * width_ + i] : GroundCell::Unknown;
  }
  std::size_t free_cells() const;
  // The centre of cell (i, j) in the map frame.
  Eigen::Vector2d centre(int i, int j) const;

  // The same cells, with every cell whose centre lies within `margin` of a free cell's centre
  // held too (a two-pass 3-4 chamfer distance, within 8 % of the Euclidean distance; 0: the
  // free cells only). Points outside the raster stay off the ground. Throws ConfigError for a
  // negative or non-finite margin.
  Ground grown(double margin) const;

  // The same ground in another frame: every point p goes to pose.transform(scale * p) (a map
  // moved by an alignment's pose, its cells rescaled). Throws ConfigError unless scale > 0.
  Ground moved(const Pose2& pose, double scale = 1.0) const;

 private:
  // The cell (i, j) that p (map frame) lies in; false outside the raster.
  bool cell_of(const Eigen::Vector2d& p, int& i, int& j) const;
  // p in the raster's cell units.
  Eigen::Vector2d local(const Eigen::Vector2d& p) const { return origin_.inverse_transform(p) / cell_; }

  Pose2 origin_;
  double cell_ = 1.0;
  int width_ = 0, height_ = 0;
  std::vector<GroundCell> cells_;
  std::vector<std::uint8_t> held_;  // 1: free, or within the margin of a free cell
};

}  // namespace echoloc
