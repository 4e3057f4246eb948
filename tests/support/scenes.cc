#include "support/scenes.h"

#include <cmath>
#include <numbers>

#include "data/rings.h"
#include "data/simulator.h"
#include "data/trajectory.h"
#include "maps/derive.h"
#include "maps/free_space.h"

namespace echoloc::testing {
namespace {

using V = Eigen::Vector2d;

void add(std::vector<Feature>& to, const std::vector<Feature>& from) { to.insert(to.end(), from.begin(), from.end()); }

TestScene finish(std::string name, std::vector<Feature> walls, std::vector<Feature> extra,
                 std::vector<Eigen::AlignedBox2d> free) {
  FeatureMap m{std::move(name), std::move(walls)};
  m = derive_corners_and_edges(m);
  add(m.features, extra);
  return {std::move(m), std::move(free)};
}

// Clockwise box: an obstacle whose free space is outside.
std::vector<Feature> obstacle_box(V lo, V hi) { return polygon_walls({lo, V(lo.x(), hi.y()), hi, V(hi.x(), lo.y())}); }

}  // namespace

TestScene rectangle_room(double w, double h) {
  return finish("rectangle", polygon_walls({V(0, 0), V(w, 0), V(w, h), V(0, h)}), {},
                {Eigen::AlignedBox2d(V(0, 0), V(w, h))});
}

TestScene l_room() {
  std::vector<Feature> walls = polygon_walls({V(0, 0), V(8, 0), V(8, 4), V(4, 4), V(4, 7), V(0, 7)});
  add(walls, obstacle_box(V(5.5, 1.2), V(6.7, 2.0)));  // the display case
  return finish("l-room", walls, {{Target::cylinder(V(2.0, 2.2), 0.25), {}}},
                {Eigen::AlignedBox2d(V(0, 0), V(8, 4)), Eigen::AlignedBox2d(V(0, 4), V(4, 7))});
}

TestScene corridor(double length, unsigned seed) {
  const double width = 2.2, depth = 0.35;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> gap(1.5, 4.5), door(0.8, 1.6);
  // Recess intervals [x0, x1] along each side, irregular so no stretch repeats exactly.
  auto recesses = [&] {
    std::vector<std::pair<double, double>> r;
    for (double x = gap(rng); x + 2.0 < length; x += gap(rng)) {
      const double w = door(rng);
      r.emplace_back(x, x + w);
      x += w;
    }
    return r;
  };
  const auto bottom = recesses(), top = recesses();
  std::vector<V> v{V(0, 0)};
  for (auto [x0, x1] : bottom) {
    v.insert(v.end(), {V(x0, 0), V(x0, -depth), V(x1, -depth), V(x1, 0)});
  }
  v.insert(v.end(), {V(length, 0), V(length, width)});
  for (auto it = top.rbegin(); it != top.rend(); ++it) {
    const double x0 = length - it->second, x1 = length - it->first;  // mirrored positions
    v.insert(v.end(), {V(x1, width), V(x1, width + depth), V(x0, width + depth), V(x0, width)});
  }
  v.push_back(V(0, width));
  return finish("corridor", polygon_walls(v), {}, {Eigen::AlignedBox2d(V(0, 0), V(length, width))});
}

TestScene gallery() {
  std::vector<Feature> walls = polygon_walls({V(0, 0), V(10, 0), V(10, 10), V(0, 10)});
  add(walls, obstacle_box(V(2.0, 6.5), V(3.6, 7.3)));
  add(walls, obstacle_box(V(6.8, 2.2), V(7.4, 3.9)));
  std::vector<Feature> pillars;
  for (V c : {V(3.3, 3.3), V(6.7, 3.3), V(3.3, 5.0), V(6.7, 6.7)}) pillars.push_back({Target::cylinder(c, 0.3), {}});
  return finish("gallery", walls, pillars, {Eigen::AlignedBox2d(V(0, 0), V(10, 10))});
}

TestScene room_grid(int nx, int ny, double room, double door, double wall, unsigned seed) {
  const double L = room, h = 0.5 * wall;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> offset(0.6, L - 0.6 - door);
  // Door offsets from the lower (left) end of each wall between rooms: v[i][j] on x = i L between
  // rows j and j + 1, w[i][j] on y = j L between columns i and i + 1.
  std::vector<std::vector<double>> v(nx + 1, std::vector<double>(ny + 1, 0.0)), w = v;
  for (int i = 1; i < nx; ++i)
    for (int j = 0; j < ny; ++j) v[i][j] = offset(rng);
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) w[i][j] = offset(rng);
  // Arms of the walls at node (i, j), from the node to the nearest door.
  auto north = [&](int i, int j) { return v[i][j]; };
  auto south = [&](int i, int j) { return L - v[i][j - 1] - door; };
  auto east = [&](int i, int j) { return w[i][j]; };
  auto west = [&](int i, int j) { return L - w[i - 1][j] - door; };
  // The outer wall, counter-clockwise, with the walls between rooms meeting it as bumps.
  std::vector<V> outer{V(0, 0)};
  for (int i = 1; i < nx; ++i)
    outer.insert(outer.end(), {V(i * L - h, 0), V(i * L - h, north(i, 0)), V(i * L + h, north(i, 0)), V(i * L + h, 0)});
  outer.push_back(V(nx * L, 0));
  for (int j = 1; j < ny; ++j) {
    const double a = nx * L - west(nx, j);
    outer.insert(outer.end(), {V(nx * L, j * L - h), V(a, j * L - h), V(a, j * L + h), V(nx * L, j * L + h)});
  }
  outer.push_back(V(nx * L, ny * L));
  for (int i = nx - 1; i >= 1; --i) {
    const double a = ny * L - south(i, ny);
    outer.insert(outer.end(), {V(i * L + h, ny * L), V(i * L + h, a), V(i * L - h, a), V(i * L - h, ny * L)});
  }
  outer.push_back(V(0, ny * L));
  for (int j = ny - 1; j >= 1; --j)
    outer.insert(outer.end(), {V(0, j * L + h), V(east(0, j), j * L + h), V(east(0, j), j * L - h), V(0, j * L - h)});
  std::vector<Feature> walls = polygon_walls(outer);
  std::vector<Eigen::AlignedBox2d> free;
  // A cross of walls at each inner junction: an obstacle (clockwise).
  for (int i = 1; i < nx; ++i)
    for (int j = 1; j < ny; ++j) {
      const double X = i * L, Y = j * L, e = east(i, j), n = north(i, j), wa = west(i, j), s = south(i, j);
      std::vector<V> cross{V(X + e, Y - h), V(X + e, Y + h), V(X + h, Y + h),  V(X + h, Y + n),
                           V(X - h, Y + n), V(X - h, Y + h), V(X - wa, Y + h), V(X - wa, Y - h),
                           V(X - h, Y - h), V(X - h, Y - s), V(X + h, Y - s),  V(X + h, Y - h)};
      add(walls, polygon_walls(std::vector<V>(cross.rbegin(), cross.rend())));
    }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) free.emplace_back(V(i * L + h, j * L + h), V((i + 1) * L - h, (j + 1) * L - h));
  return finish("room-grid", walls, {}, free);
}

Pose2 random_pose(const TestScene& scene, std::mt19937_64& rng, double clearance) {
  std::uniform_int_distribution<std::size_t> which(0, scene.free.size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (;;) {
    const Eigen::AlignedBox2d& box = scene.free[which(rng)];
    const V p = box.min() + box.sizes().cwiseProduct(V(unit(rng), unit(rng)));
    const double theta = (2.0 * unit(rng) - 1.0) * std::numbers::pi;
    if (is_free(scene.map, p, clearance)) return {p.x(), p.y(), theta};
  }
}

SonarLog l_room_drive(unsigned seed) {
  const std::vector<V> waypoints{V(1.0, 1.0), V(4.5, 1.0), V(4.5, 3.2), V(2.0, 3.2), V(2.0, 6.0)};
  std::mt19937_64 rng(seed);
  return simulate_trajectory(make_scene(l_room().map), ring_b21(), drive_path(waypoints), SimulatorConfig{},
                             OdometryConfig{}, rng);
}

MclConfig l_room_mcl_config(const SonarLog& log) {
  MclConfig c;
  c.particles = 20000;
  c.min_range = log.min_range;
  c.max_range = log.max_range;
  c.seed = 9;
  return c;
}

}  // namespace echoloc::testing
