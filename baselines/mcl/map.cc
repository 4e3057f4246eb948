#include "baselines/mcl/map.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "geometry/errors.h"

namespace echoloc {
namespace {

constexpr double kPi = std::numbers::pi;

struct Candidate {
  double range;
  double theta_t;
  int target;
  Eigen::Vector2d point;
};

// The grid's free cells dilated by `reach` cells (a square around each: a superset of the disc),
// one axis at a time.
std::vector<std::uint8_t> dilated(const FreeGrid& g, int reach) {
  auto at = [&](const std::vector<std::uint8_t>& v, int i, int j) {
    return i >= 0 && j >= 0 && i < g.nx && j < g.ny && v[std::size_t(j) * g.nx + i];
  };
  std::vector<std::uint8_t> rows(g.free.size(), 0), out(g.free.size(), 0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int d = -reach; d <= reach && !rows[std::size_t(j) * g.nx + i]; ++d)
        rows[std::size_t(j) * g.nx + i] = at(g.free, i + d, j);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int d = -reach; d <= reach && !out[std::size_t(j) * g.nx + i]; ++d)
        out[std::size_t(j) * g.nx + i] = at(rows, i, j + d);
  return out;
}

}  // namespace

MclMap::MclMap(const FeatureMap& map, const MclMapConfig& config) : config_(config), scene_(make_scene(map)) {
  const MclMapConfig& c = config_;
  c.sensor.validate();
  if (!(c.min_range >= 0.0 && c.max_range > c.min_range && std::isfinite(c.max_range)))
    throw ConfigError("mcl: need 0 <= min_range < max_range (finite)");
  if (!(c.cell > 0.0)) throw ConfigError("mcl: the table cell must be positive");
  if (c.heading_bins < 4 || c.heading_bins > 3600) throw ConfigError("mcl: heading bins must be in [4, 3600]");
  if (!(c.robot_radius >= 0.0) || !(c.sensor_reach >= 0.0) || !(c.open_reach >= 0.0))
    throw ConfigError("mcl: robot radius, sensor reach and open reach must be >= 0");
  if (scene_.targets().size() > std::size_t(kMaxTargets - 1))
    throw ConfigError("mcl: the expected-range table holds at most " + std::to_string(kMaxTargets - 1) + " targets");

  // The map's own free space where it has one (an occupancy grid's free cells), clear of the
  // walls; else free space inside the wall polygons; if the walls do not close (a map extracted
  // from scans), the cells clear of them but within open_reach of one (where a scan saw them
  // from).
  const Eigen::AlignedBox2d box = scene_.bounds();
  if (!map.free_space.empty()) {
    grid_ = free_grid(map, box, c.cell, c.robot_radius, false);
    for (int j = 0; j < grid_.ny; ++j)
      for (int i = 0; i < grid_.nx; ++i) {
        auto& f = grid_.free[std::size_t(j) * grid_.nx + i];
        f = f && map.free_space.holds(grid_.centre(i, j));
      }
  } else if (walls_closed(map)) {
    grid_ = free_grid(map, box, c.cell, c.robot_radius);
  } else {
    grid_ = free_grid(map, box, c.cell, c.robot_radius, false);
    const FreeGrid far = free_grid(map, box, c.cell, std::max(c.open_reach, c.robot_radius), false);
    for (std::size_t k = 0; k < grid_.free.size(); ++k) grid_.free[k] = grid_.free[k] && !far.free[k];
  }
  for (int k = 0; k < static_cast<int>(grid_.free.size()); ++k)
    if (grid_.free[k]) free_list_.push_back(k);
  if (free_list_.empty()) throw InputError("map '" + map.name + "': no free space for the robot");

  // A sensor is within sensor_reach of a free robot centre: the table covers the free cells
  // dilated by that much (one more cell for the centre's offset in its cell).
  const std::vector<std::uint8_t> near = dilated(grid_, static_cast<int>(std::ceil(c.sensor_reach / c.cell)) + 1);
  row_of_cell_.assign(grid_.free.size(), -1);
  int rows = 0;
  for (std::size_t k = 0; k < near.size(); ++k)
    if (near[k]) row_of_cell_[k] = rows++;
  table_.resize(std::size_t(rows) * c.heading_bins);
  for (int cell = 0; cell < static_cast<int>(row_of_cell_.size()); ++cell)
    if (row_of_cell_[cell] >= 0) fill_row(cell, table_.data() + std::size_t(row_of_cell_[cell]) * c.heading_bins);

  for (const Target& t : scene_.targets()) {
    RangeTarget r{t.a, Eigen::Vector2d::Zero(), t.type == TargetType::Cylinder ? t.radius : 0.0,
                  t.type == TargetType::Plane};
    if (r.plane) r.u = (t.b - t.a).normalized();
    ranges_.push_back(r);
  }
}

// first_echo (data/simulator.h) at the cell centre for every bin-centre heading at once:
// candidates in order of range, each filling the still empty bins of its cone if unoccluded.
void MclMap::fill_row(int cell, std::uint16_t* bins) const {
  const MclMapConfig& c = config_;
  const int nb = c.heading_bins;
  const Eigen::Vector2d s = grid_.centre(cell % grid_.nx, cell / grid_.nx);
  Eigen::AlignedBox2d reach(s);
  reach.min().array() -= c.max_range;
  reach.max().array() += c.max_range;
  std::vector<int> near;
  scene_.query(reach, near);
  std::vector<Candidate> candidates;
  for (int k : near) {
    const Prediction p = target_geometry(s, scene_.targets()[k]);
    if (p.visible() && p.range >= c.min_range && p.range <= c.max_range)
      candidates.push_back({p.range, p.theta_t, k, p.point});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.range < b.range || (a.range == b.range && a.target < b.target);
  });
  std::fill(bins, bins + nb, kNoEcho);
  const double width = 2.0 * kPi / nb;
  auto heading = [&](int b) { return -kPi + (b + 0.5) * width; };
  int empty = nb;
  std::vector<int> cone;
  for (const Candidate& t : candidates) {
    if (empty == 0) break;
    cone.clear();
    const double beta = c.cone(scene_.targets()[t.target].type);
    const int lo = static_cast<int>(std::floor((t.theta_t - 0.5 * beta + kPi) / width)) - 1;
    const int hi = static_cast<int>(std::ceil((t.theta_t + 0.5 * beta + kPi) / width)) + 1;
    for (int b = lo; b <= hi && b < lo + nb; ++b) {
      const int w = ((b % nb) + nb) % nb;
      if (bins[w] == kNoEcho && in_cone(heading(w), t.theta_t, beta)) cone.push_back(w);
    }
    if (cone.empty() || scene_.occluded(s, t.point, t.target)) continue;
    for (int w : cone) bins[w] = static_cast<std::uint16_t>(t.target);
    empty -= static_cast<int>(cone.size());
  }
}

int MclMap::cell_index(const Eigen::Vector2d& p) const {
  const double fx = (p.x() - grid_.origin.x()) / grid_.cell, fy = (p.y() - grid_.origin.y()) / grid_.cell;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < grid_.nx && fy < grid_.ny)) return -1;
  return static_cast<int>(fy) * grid_.nx + static_cast<int>(fx);
}

bool MclMap::free(const Eigen::Vector2d& p) const {
  const int c = cell_index(p);
  return c >= 0 && grid_.free[c];
}

Pose2 MclMap::sample_free_pose(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int cell = free_list_[std::uniform_int_distribution<std::size_t>(0, free_list_.size() - 1)(rng)];
  const Eigen::Vector2d p =
      grid_.origin + grid_.cell * Eigen::Vector2d(cell % grid_.nx + unit(rng), cell / grid_.nx + unit(rng));
  return {p.x(), p.y(), (2.0 * unit(rng) - 1.0) * kPi};
}

std::optional<double> MclMap::expected_range(const Eigen::Vector2d& s, double heading) const {
  const int r = row(s);
  if (r < 0) return std::nullopt;
  const int nb = config_.heading_bins;
  const int b = std::min(nb - 1, static_cast<int>((wrap_angle(heading) + kPi) * (nb / (2.0 * kPi))));
  const std::uint16_t k = table_[std::size_t(r) * nb + b];
  if (k == kNoEcho) return std::nullopt;
  const RangeTarget& t = ranges_[k];
  const Eigen::Vector2d d = s - t.a;
  if (t.plane) return std::abs(t.u.x() * d.y() - t.u.y() * d.x());  // perpendicular distance
  return std::max(0.0, d.norm() - t.radius);                        // point: distance; cylinder: to its surface
}

long long MclMap::locality_key(const Eigen::Vector2d& p) const {
  const long long j = std::llround(std::floor((p.y() - grid_.origin.y()) / grid_.cell));
  return j * (grid_.nx + 1) + std::llround(std::floor((p.x() - grid_.origin.x()) / grid_.cell));
}

std::size_t MclMap::table_bytes() const {
  return table_.size() * sizeof(std::uint16_t) + row_of_cell_.size() * sizeof(int) + grid_.free.size() +
         free_list_.size() * sizeof(int) + ranges_.size() * sizeof(RangeTarget);
}

}  // namespace echoloc
