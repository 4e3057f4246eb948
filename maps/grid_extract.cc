#include "maps/grid_extract.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "geometry/distances.h"
#include "geometry/errors.h"
#include "maps/free_space.h"
#include "maps/wall_index.h"

namespace echoloc {
namespace {

// Step 1: the grid with 8-connected occupied blobs of at most max_cells cells cleared.
OccupancyGrid without_speckle(const OccupancyGrid& grid, int max_cells, GridExtractStats& stats) {
  OccupancyGrid out = grid;
  if (max_cells <= 0) return out;
  const int w = grid.width, h = grid.height;
  std::vector<std::uint8_t> seen(grid.cells.size(), 0);
  std::vector<int> blob, stack;
  for (int start = 0; start < int(grid.cells.size()); ++start) {
    if (seen[start] || grid.cells[start] != Cell::Occupied) continue;
    blob.clear();
    stack.assign(1, start);
    seen[start] = 1;
    bool touches_free = false;
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      blob.push_back(k);
      const int i = k % w, j = k / w;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ni = i + di, nj = j + dj;
          if ((di == 0 && dj == 0) || ni < 0 || nj < 0 || ni >= w || nj >= h) continue;
          const int n = nj * w + ni;
          if (grid.cells[n] == Cell::Free) touches_free = true;
          if (grid.cells[n] == Cell::Occupied && !seen[n]) seen[n] = 1, stack.push_back(n);
        }
      if (int(blob.size()) > max_cells) {  // not speckle: mark the rest of the blob seen
        while (!stack.empty()) {
          const int m = stack.back();
          stack.pop_back();
          const int mi = m % w, mj = m / w;
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const int ni = mi + di, nj = mj + dj;
              if (ni < 0 || nj < 0 || ni >= w || nj >= h) continue;
              const int n = nj * w + ni;
              if (grid.cells[n] == Cell::Occupied && !seen[n]) seen[n] = 1, stack.push_back(n);
            }
        }
        break;
      }
    }
    if (int(blob.size()) > max_cells) continue;
    ++stats.speckle_blobs;
    stats.speckle_cells += blob.size();
    for (int k : blob) out.cells[k] = touches_free ? Cell::Free : Cell::Unknown;
  }
  return out;
}

int speckle_cells(const OccupancyGrid& grid, const GridExtractConfig& c) {
  return int(std::floor(c.max_speckle_area / (grid.resolution * grid.resolution) + 1e-9));
}

// Step 2: chamfer (3-4) distance of every cell to the nearest non-free cell, in thirds of a cell.
std::vector<std::uint16_t> clearance(const OccupancyGrid& grid) {
  const int w = grid.width, h = grid.height;
  constexpr int kFar = std::numeric_limits<std::uint16_t>::max();
  std::vector<std::uint16_t> d(grid.cells.size());
  for (std::size_t k = 0; k < d.size(); ++k) d[k] = grid.cells[k] == Cell::Free ? kFar : 0;
  auto relax = [&](int k, int n, int cost) {
    if (d[n] + cost < d[k]) d[k] = std::uint16_t(std::min(kFar, d[n] + cost));
  };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const int k = j * w + i;
      if (!d[k]) continue;
      if (i == 0 || j == 0 || i == w - 1 || j == h - 1) {  // the grid's edge is unknown
        d[k] = 3;
        continue;
      }
      relax(k, k - 1, 3), relax(k, k - w, 3), relax(k, k - w - 1, 4), relax(k, k - w + 1, 4);
    }
  for (int j = h - 2; j >= 1; --j)
    for (int i = w - 2; i >= 1; --i) {
      const int k = j * w + i;
      if (!d[k]) continue;
      relax(k, k + 1, 3), relax(k, k + w, 3), relax(k, k + w + 1, 4), relax(k, k + w - 1, 4);
    }
  return d;
}

// Step 2: the laser poses, in cells (centres).
std::vector<Eigen::Vector2i> scan_poses(const OccupancyGrid& grid, const GridExtractConfig& c) {
  const std::vector<std::uint16_t> d = clearance(grid);
  const int block =
      int(std::clamp(std::round(c.pose_spacing / grid.resolution), 1.0, double(std::max(grid.width, grid.height))));
  const double need = std::min(65535.0, 3.0 * (c.min_clearance / grid.resolution + 0.5));
  std::vector<Eigen::Vector2i> poses;
  for (int bj = 0; bj < grid.height; bj += block)
    for (int bi = 0; bi < grid.width; bi += block) {
      int best = -1, best_d = 0;
      for (int j = bj; j < std::min(grid.height, bj + block); ++j)
        for (int i = bi; i < std::min(grid.width, bi + block); ++i) {
          const int v = d[std::size_t(j) * grid.width + i];
          if (v > best_d) best_d = v, best = j * grid.width + i;
        }
      if (best >= 0 && best_d >= need) poses.push_back({best % grid.width, best / grid.width});
    }
  return poses;
}

bool beside_occupied(const OccupancyGrid& grid, int i, int j) {
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di)
      if (grid.at(i + di, j + dj) == Cell::Occupied) return true;
  return false;
}

// Step 3: one virtual scan from the centre of cell `at`.
ScanPoints scan_from(const OccupancyGrid& grid, const Eigen::Vector2i& at, const GridExtractConfig& c) {
  ScanPoints scan;
  const Eigen::Vector2d o(at.x() + 0.5, at.y() + 0.5);  // cell units
  scan.origins.push_back(grid.to_map(grid.resolution * o));
  const double reach = c.max_range / grid.resolution;
  const int beams = std::max(8, int(std::lround(2.0 * std::numbers::pi / c.beam_step)));
  bool gap = false;
  for (int b = 0; b < beams; ++b) {
    const double angle = 2.0 * std::numbers::pi * b / beams;
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    int i = at.x(), j = at.y();
    const int si = dir.x() > 0 ? 1 : -1, sj = dir.y() > 0 ? 1 : -1;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double di = dir.x() != 0.0 ? 1.0 / std::abs(dir.x()) : kInf;
    const double dj = dir.y() != 0.0 ? 1.0 / std::abs(dir.y()) : kInf;
    double ti = dir.x() != 0.0 ? ((dir.x() > 0 ? i + 1 : i) - o.x()) / dir.x() : kInf;
    double tj = dir.y() != 0.0 ? ((dir.y() > 0 ? j + 1 : j) - o.y()) / dir.y() : kInf;
    std::optional<double> hit;
    for (;;) {
      double t;
      if (ti < tj) {
        t = ti, ti += di, i += si;
      } else {
        t = tj, tj += dj, j += sj;
      }
      if (t > reach || !grid.inside(i, j)) break;
      const Cell cell = grid.cells[std::size_t(j) * grid.width + i];
      if (cell == Cell::Occupied) {
        hit = t;
        break;
      }
      if (cell == Cell::Unknown) {  // the hidden side of a wall (or a gap in a dotted one), or the frontier
        if (beside_occupied(grid, i, j)) hit = t;
        break;
      }
    }
    if (!hit) {
      gap = true;
      continue;
    }
    scan.points.push_back(grid.to_map(grid.resolution * (o + *hit * dir)));
    scan.after_gap.push_back(gap);
    gap = false;
  }
  if (gap) scan.after_gap.push_back(1);
  return scan;
}

// Step 4: the extraction's tolerances raised to the grid's staircase.
ExtractConfig scaled(ExtractConfig e, double s) {
  e.scan.split_tolerance = std::max(e.scan.split_tolerance, 0.6 * s);
  e.scan.break_distance = std::max(e.scan.break_distance, 2.0 * s);
  e.scan.circle_tolerance = std::max(e.scan.circle_tolerance, 0.3 * s);
  e.scan.max_vertex_gap = std::max(e.scan.max_vertex_gap, 3.0 * s);
  e.merge_distance = std::max(e.merge_distance, 0.6 * s);
  e.duplicate_distance = std::max(e.duplicate_distance, 1.5 * s);
  e.fit_distance = std::max(e.fit_distance, s);
  e.cylinder_distance = std::max(e.cylinder_distance, s);
  e.point_distance = std::min(0.9, std::max(e.point_distance, 1.5 * s));
  return e;
}

Eigen::Vector2i cell_of(const OccupancyGrid& grid, const Eigen::Vector2d& p) {
  const Eigen::Vector2d g = grid.origin.inverse_transform(p) / grid.resolution;
  return {int(std::floor(g.x())), int(std::floor(g.y()))};
}

bool near_frontier(const OccupancyGrid& grid, const Eigen::Vector2d& p, double distance) {
  const Eigen::Vector2i c = cell_of(grid, p);
  const int r = int(std::ceil(distance / grid.resolution));
  for (int j = c.y() - r; j <= c.y() + r; ++j)
    for (int i = c.x() - r; i <= c.x() + r; ++i) {
      if (grid.at(i, j) != Cell::Unknown || (grid.centre(i, j) - p).norm() > distance) continue;
      if (grid.at(i - 1, j) == Cell::Free || grid.at(i + 1, j) == Cell::Free || grid.at(i, j - 1) == Cell::Free ||
          grid.at(i, j + 1) == Cell::Free)
        return true;
    }
  return false;
}

std::vector<ScanPoints> scans_of(const OccupancyGrid& clean, const GridExtractConfig& c, GridExtractStats& stats) {
  const std::vector<Eigen::Vector2i> poses = scan_poses(clean, c);
  stats.poses = poses.size();
  std::vector<ScanPoints> scans;
  scans.reserve(poses.size());
  for (const Eigen::Vector2i& p : poses) {
    ScanPoints s = scan_from(clean, p, c);
    if (!s.points.empty()) scans.push_back(std::move(s));
  }
  return scans;
}

// Rasterize: whether the cell centred at p is drawn for plane t. A one-sided wall fills the row
// of cells just behind it (centres 0 to one cell beyond the line, on the side away from free
// space), so the face the free side sees lies within half a cell of the line; a two-sided wall
// fills the cells whose centres lie within half a cell.
bool behind(const Target& t, const Eigen::Vector2d& p, double cell) {
  const Eigen::Vector2d d = (t.b - t.a).normalized();
  const double along = (p - t.a).dot(d), length = (t.b - t.a).norm();
  if (along < -0.5 * cell || along > length + 0.5 * cell) return false;
  const double left = d.x() * (p - t.a).y() - d.y() * (p - t.a).x();
  if (t.free_side == FreeSide::Both) return std::abs(left) <= 0.5 * cell;
  const double back = t.free_side == FreeSide::Left ? -left : left;
  return back >= 0.0 && back < cell;
}

}  // namespace

void GridExtractConfig::validate() const {
  extract.validate();
  auto require = [](bool ok, const char* what) {
    if (!ok) throw ConfigError(std::string("grid extract: ") + what);
  };
  require(max_speckle_area >= 0.0, "max_speckle_area must be >= 0");
  require(pose_spacing > 0.0, "pose_spacing must be > 0");
  require(min_clearance >= 0.0, "min_clearance must be >= 0");
  require(beam_step > 0.0 && beam_step <= 10.0 * kDeg, "beam_step must be in (0, 10] degrees");
  require(max_range > 0.0, "max_range must be > 0");
  require(frontier_distance >= 0.0, "frontier_distance must be >= 0");
}

std::vector<ScanPoints> grid_scans(const OccupancyGrid& grid, const GridExtractConfig& c) {
  c.validate();
  GridExtractStats stats;
  return scans_of(without_speckle(grid, speckle_cells(grid, c), stats), c, stats);
}

GridExtraction extract_grid(const OccupancyGrid& grid, const GridExtractConfig& c) {
  c.validate();
  GridExtraction out;
  GridExtractStats& stats = out.stats;
  const OccupancyGrid clean = without_speckle(grid, speckle_cells(grid, c), stats);
  std::vector<ScanPoints> scans = scans_of(clean, c, stats);
  if (scans.empty())
    throw InputError("no free cell " + std::to_string(c.min_clearance) +
                     " m clear of occupied and unknown cells sees a wall: nothing to extract");
  out.used = scaled(c.extract, grid.resolution);
  Extraction ex = extract_map(scans, out.used);
  scans.clear();
  scans.shrink_to_fit();
  stats.extract = ex.stats;
  for (Feature& f : ex.map.features) {  // step 5
    if (f.target.type == TargetType::Edge && near_frontier(clean, f.target.a, c.frontier_distance)) {
      ++stats.frontier_edges;
      continue;
    }
    out.map.features.push_back(std::move(f));
  }
  std::tie(stats.boundary_cells, stats.covered_cells) = boundary_coverage(clean, out.map, grid.resolution);
  std::vector<GroundCell> cells(clean.cells.size());  // step 7
  for (std::size_t k = 0; k < cells.size(); ++k)
    cells[k] = clean.cells[k] == Cell::Free       ? GroundCell::Free
               : clean.cells[k] == Cell::Occupied ? GroundCell::Occupied
                                                  : GroundCell::Unknown;
  out.map.free_space = Ground(clean.origin, clean.resolution, clean.width, clean.height, std::move(cells));
  return out;
}

std::pair<std::size_t, std::size_t> boundary_coverage(const OccupancyGrid& grid, const FeatureMap& map,
                                                      double distance) {
  const WallIndex index(map);
  std::size_t boundary = 0, covered = 0;
  for (int j = 0; j < grid.height; ++j)
    for (int i = 0; i < grid.width; ++i) {
      if (grid.at(i, j) != Cell::Occupied) continue;
      if (grid.at(i - 1, j) != Cell::Free && grid.at(i + 1, j) != Cell::Free && grid.at(i, j - 1) != Cell::Free &&
          grid.at(i, j + 1) != Cell::Free)
        continue;
      ++boundary;
      covered += index.near(grid.centre(i, j), distance);
    }
  return {boundary, covered};
}

OccupancyGrid rasterize(const FeatureMap& map, double resolution, double margin, std::size_t max_cells) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) throw ConfigError("rasterize: resolution must be > 0");
  if (!(margin >= 0.0)) throw ConfigError("rasterize: margin must be >= 0");
  Eigen::AlignedBox2d box;
  for (const Feature& f : map.features) {
    const Target& t = f.target;
    box.extend(t.a);
    if (t.type == TargetType::Plane) box.extend(t.b);
    if (t.type == TargetType::Cylinder) {
      box.extend(Eigen::Vector2d(t.a.array() - t.radius));
      box.extend(Eigen::Vector2d(t.a.array() + t.radius));
    }
  }
  if (box.isEmpty()) throw InputError("rasterize: the map has no features");
  box.min().array() -= margin;
  box.max().array() += margin;
  const double nx = std::max(1.0, std::ceil(box.sizes().x() / resolution)),
               ny = std::max(1.0, std::ceil(box.sizes().y() / resolution));
  if (nx * ny > double(max_cells))
    throw ConfigError("rasterize: " + std::to_string(std::size_t(nx)) + " x " + std::to_string(std::size_t(ny)) +
                      " cells exceed the limit of " + std::to_string(max_cells));
  OccupancyGrid grid;
  grid.width = int(nx);
  grid.height = int(ny);
  grid.resolution = resolution;
  grid.origin = {box.min().x(), box.min().y(), 0.0};
  grid.cells.assign(std::size_t(grid.width) * grid.height, Cell::Unknown);
  // The map's own free space if it has one, else the rule of maps/free_space.h.
  const bool own = !map.free_space.empty();
  const FreeGrid free = own ? FreeGrid{} : free_grid(map, box, resolution, 0.0, walls_closed(map), max_cells);
  for (int j = 0; j < grid.height; ++j)
    for (int i = 0; i < grid.width; ++i)
      if (own ? map.free_space.holds(grid.centre(i, j)) : free.at(i, j))
        grid.cells[std::size_t(j) * grid.width + i] = Cell::Free;
  const double half = 0.5 * resolution;
  for (const Feature& f : map.features) {
    const Target& t = f.target;
    if (t.type != TargetType::Plane && t.type != TargetType::Cylinder) continue;
    const double reach = t.type == TargetType::Cylinder ? t.radius + half : half;
    Eigen::AlignedBox2d b(t.a.array() - reach, t.a.array() + reach);
    if (t.type == TargetType::Plane)
      b.extend(Eigen::Vector2d(t.b.array() - reach)).extend(Eigen::Vector2d(t.b.array() + reach));
    const int i0 = std::max(0, int(std::floor((b.min().x() - box.min().x()) / resolution)));
    const int j0 = std::max(0, int(std::floor((b.min().y() - box.min().y()) / resolution)));
    const int i1 = std::min(grid.width - 1, int(std::floor((b.max().x() - box.min().x()) / resolution)));
    const int j1 = std::min(grid.height - 1, int(std::floor((b.max().y() - box.min().y()) / resolution)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d p = grid.centre(i, j);
        const bool on = t.type == TargetType::Plane ? behind(t, p, resolution) : (p - t.a).norm() <= t.radius + half;
        if (on) grid.cells[std::size_t(j) * grid.width + i] = Cell::Occupied;
      }
  }
  return grid;
}

}  // namespace echoloc
