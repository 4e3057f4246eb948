#pragma once
// What Monte Carlo localization (baselines/mcl/mcl.h) precomputes per map, so that a particle's
// likelihood costs a table look-up per sonar instead of a ray cast:
//
//  - where the robot can be: a grid of cells whose centres keep `robot_radius` from every wall
//    and cylinder, and lie in the map's free space if it carries one (an occupancy grid's free
//    cells, FeatureMap::free_space), else inside the map's closed wall polygons
//    (maps/free_space.h's rule; if the walls do not close, as in a map extracted from scans,
//    the free cells are those clear of the walls but within open_reach of one);
//  - what each sonar would hear: for every cell a sensor can be in (within sensor_reach of a
//    free cell) and every heading bin, the target of the first echo a sensor at the cell centre
//    pointing at the bin centre receives under the relocator's measurement model: the nearest
//    target whose perpendicular return is within beta/2 of the axis (Eq. 3.2; optionally a cone
//    per target type, as the simulator's realistic sonar), within the range
//    limits, from its reflecting side and not occluded (geometry/scene.h, the physics of
//    data/simulator.h's first_echo, batched over the headings of a cell). A particle's expected
//    range is then the exact distance from its sensor to that target (Sec. 3.1), so position
//    enters exactly and only the choice of target is quantised to the cell and the bin.
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose2.h"
#include "geometry/scene.h"
#include "geometry/sensor_model.h"
#include "maps/feature_map.h"
#include "maps/free_space.h"

namespace echoloc {

struct MclMapConfig {
  // The visibility cone per target type (Eq. 3.2): the search's own sensor model
  // (geometry/sensor_model.h; by default the realistic Polaroid ring: planes 30, corners 40,
  // edges 15, cylinders 30 degrees).
  SensorModel sensor;
  double cone(TargetType t) const { return sensor.cone(t); }
  double min_range = 0.0, max_range = 10.0;  // metres
  double cell = 0.1;                         // metres: table resolution in x and y
  int heading_bins = 72;                     // table resolution in sensor heading (5 deg)
  double robot_radius = 0.3;                 // metres: a robot centre keeps this clear of walls
  double sensor_reach = 0.5;                 // metres: the farthest a sensor is from the robot centre
  double open_reach = 2.5;                   // metres: free space near the walls of an open map
};

class MclMap {
 public:
  static constexpr int kMaxTargets = 65535;  // table entries are 16-bit
  // Throws ConfigError for a bad config or a map of more than kMaxTargets targets, InputError
  // if the map has no free space.
  MclMap(const FeatureMap& map, const MclMapConfig& config);

  const MclMapConfig& config() const { return config_; }
  const Scene& scene() const { return scene_; }

  // Can the robot's centre be at p?
  bool free(const Eigen::Vector2d& p) const;
  // A pose uniform over the free cells (uniform within the cell, heading uniform).
  Pose2 sample_free_pose(std::mt19937_64& rng) const;
  std::size_t free_cells() const { return free_list_.size(); }

  // The expected range of a sensor at `sensor` (map frame): the table's target at the sensor's
  // cell and heading bin, its range from the sensor's exact position; empty for no echo, or if
  // the sensor is off the table (in or behind a wall).
  std::optional<double> expected_range(const Pose2& sensor) const {
    return expected_range(sensor.translation(), sensor.theta);
  }
  std::optional<double> expected_range(const Eigen::Vector2d& position, double heading) const;
  // False if the sensor position is off the table.
  bool on_table(const Eigen::Vector2d& p) const { return row(p) >= 0; }

  std::size_t table_bytes() const;
  // A key that orders positions row by row of the table's cells (for memory locality).
  long long locality_key(const Eigen::Vector2d& p) const;

 private:
  int cell_index(const Eigen::Vector2d& p) const;  // -1 outside the grid
  int row(const Eigen::Vector2d& p) const {
    const int c = cell_index(p);
    return c < 0 ? -1 : row_of_cell_[c];
  }
  static constexpr std::uint16_t kNoEcho = 0xFFFF;
  void fill_row(int cell, std::uint16_t* bins) const;

  // A target reduced to what its range needs: a plane's point and unit direction (range = the
  // perpendicular distance), a point's position, a cylinder's centre and radius.
  struct RangeTarget {
    Eigen::Vector2d a, u;
    double radius;
    bool plane;
  };

  MclMapConfig config_;
  Scene scene_;
  FreeGrid grid_;
  std::vector<int> free_list_;        // cells where the robot can be
  std::vector<int> row_of_cell_;      // cell -> table row, -1 if off the table
  std::vector<std::uint16_t> table_;  // rows x heading_bins target indices, kNoEcho: none
  std::vector<RangeTarget> ranges_;
};

}  // namespace echoloc
