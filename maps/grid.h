#pragma once
// Occupancy grids in the ROS map_server format: a YAML file (image, resolution, origin, negate,
// occupied_thresh, free_thresh, mode) beside a PGM (P5, 8-bit) or PNG image. The way a user's
// own SLAM map (gmapping, slam_toolbox, Cartographer, nav2) comes in, and the way an Echoloc map
// goes out to AMCL or nav2 (`echoloc map rasterize`).
//
// Reading follows map_server's trinary mode: a pixel of grey value v (0..255; colour images
// are converted to grey, alpha ignored) has occupancy p = (255 - v) / 255, or v / 255 with
// `negate: 1`; p > occupied_thresh is occupied, p < free_thresh free, anything between unknown.
// Image row 0 is the top of the map: cell (i, j) is image column i, row height - 1 - j, and its
// centre lies at origin * (resolution (i + 1/2), resolution (j + 1/2)), origin = (x, y, yaw) the
// pose of the lower-left pixel's outer corner (yaw honoured, counter-clockwise).
//
// Grey walls: some maps draw walls in mid-grey (both Willow Garage maps: 96-191, where the
// stated 0.65 threshold marks only a few hundred wall pixels occupied). The reader finds the
// unknown fill (the most common grey that the thresholds call unknown) and counts the pixels
// clearly darker than it (p above the fill's by grey_margin). If the stated threshold marks
// fewer than half of those occupied, the occupied threshold is lowered to the fill's p plus
// grey_margin and the report says so (GridReport::decision); otherwise the thresholds stand.
//
// Every defect is an InputError "<file>: <problem>" naming the YAML or the image: not YAML,
// `image` or `resolution` missing, a non-positive or non-finite resolution, a bad origin,
// negate or threshold, a missing, unreadable or undecodable image, a 16-bit or truncated PGM,
// an image larger than GridLimits::max_cells.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose2.h"

namespace echoloc {

enum class Cell : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

struct OccupancyGrid {
  int width = 0, height = 0;  // cells
  double resolution = 0.05;   // metres per cell
  Pose2 origin;               // pose of cell (0, 0)'s outer (lower-left) corner in the map frame
  std::vector<Cell> cells;    // row-major from the bottom row up: cell (i, j) at j * width + i

  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  Cell at(int i, int j) const { return inside(i, j) ? cells[std::size_t(j) * width + i] : Cell::Unknown; }
  // A point given in grid metres (cell (i, j) spans [i, i + 1) x [j, j + 1) times resolution)
  // in the map frame.
  Eigen::Vector2d to_map(const Eigen::Vector2d& grid_metres) const { return origin.transform(grid_metres); }
  Eigen::Vector2d centre(int i, int j) const { return to_map(resolution * Eigen::Vector2d(i + 0.5, j + 0.5)); }
};

struct GridLimits {
  std::size_t max_cells = 25'000'000;       // pixels (5000 x 5000: 250 m square at 0.05 m); ~10 bytes each at peak
  std::size_t max_file_bytes = 256u << 20;  // image and YAML files
};

struct GridReadConfig {
  // Grey walls (above): a pixel counts as clearly darker than the unknown fill when its
  // occupancy exceeds the fill's by this much (0.10: 26 grey levels; the Willow maps' walls lie
  // 14-109 levels below their fill of 205, their free pixels above it).
  double grey_margin = 0.10;
};

struct GridReport {
  std::string image;                                   // path of the image read
  double occupied_thresh = 0.65, free_thresh = 0.196;  // as stated in the YAML
  double occupied_used = 0.65;                         // the occupied threshold applied
  int unknown_grey = -1;                               // the unknown fill's grey value (-1: none)
  std::size_t free = 0, occupied = 0, unknown = 0;     // cells of each class
  std::size_t occupied_stated = 0;                     // cells the stated threshold marks occupied
  std::size_t darker = 0;                              // cells clearly darker than the fill
  std::string decision;                                // one sentence: what the reader decided
};

struct GridRead {
  OccupancyGrid grid;
  GridReport report;
};

// Reads the YAML at `yaml_path` and the image it names (relative to the YAML's folder).
GridRead read_grid(const std::string& yaml_path, const GridLimits& limits = {}, const GridReadConfig& config = {});

// Writes `grid` as map_server trinary YAML at `yaml_path` and an 8-bit PGM beside it (same name,
// .pgm): occupied 0, free 254, unknown 205, thresholds 0.65 and 0.196. Throws InputError naming
// the file when a write fails.
void write_grid(const OccupancyGrid& grid, const std::string& yaml_path);

}  // namespace echoloc
