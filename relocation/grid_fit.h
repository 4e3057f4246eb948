#pragma once
// Dense registration of an occupancy grid (maps/grid.h) to laser points in another frame (a
// log's, data/carmen.h): the reference a feature alignment (relocation/align.h) of the grid's
// extracted map is measured against, and the check of the grid's stated resolution.
//
// Iterative closest points, point to point: every laser point q is taken into the grid's frame
// by the current transform and paired with the centre c of the nearest occupied cell within
// `reach` (a brushfire over the grid, once); the transform minimising sum |s R c + t - q|^2
// over the pairs is solved in closed form (Umeyama 1991; s = 1 when the scale is not fitted).
// The reach shrinks from max_distance to min_distance over the rounds (trimming the pairs with
// furniture and people that the grid does not hold), and the rounds stop when the transform
// moves less than a millimetre. The fitted scale says how far the grid's resolution is off: a
// cell is resolution * s metres in the points' frame.
#include <cstddef>
#include <span>

#include <Eigen/Core>

#include "geometry/pose2.h"
#include "maps/grid.h"

namespace echoloc {

struct GridFitConfig {
  double max_distance = 0.50;  // metres: first round's reach (a feature alignment is within it)
  double min_distance = 0.10;  // metres: last rounds' reach (two cells of 0.05 m)
  int rounds = 40;
  bool fit_scale = false;

  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

struct GridFit {
  Pose2 pose;          // the grid's frame in the points' frame: q = s R(theta) c + (x, y)
  double scale = 1.0;  // s
  double rms = 0.0;    // metres, over the pairs of the last round
  std::size_t pairs = 0, points = 0;
  int rounds = 0;
};

// `initial`: the grid's frame in the points' frame to start from (a feature alignment's answer).
// Throws InputError if the grid has no occupied cell or no point finds one within reach.
GridFit fit_grid(const OccupancyGrid& grid, std::span<const Eigen::Vector2d> points, const Pose2& initial,
                 const GridFitConfig& config = {});

}  // namespace echoloc
