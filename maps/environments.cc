#include "maps/environments.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>

#include "geometry/errors.h"
#include "maps/derive.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
using Box = Eigen::AlignedBox2d;

// Output precision. A value is rounded to the double nearest k / per_metre, which the JSON
// writer prints as the short decimal, so the files do not depend on the last bit of the
// arithmetic (or on whether the compiler fuses a multiply-add).
double round_to(double v, double per_metre) {
  const double r = std::round(v * per_metre) / per_metre;
  return r == 0.0 ? 0.0 : r;  // never "-0.0"
}
V mm(const V& p) { return {round_to(p.x(), 1000.0), round_to(p.y(), 1000.0)}; }

// Uniform draws that are the same on every platform: std::mt19937's sequence is fixed by the
// standard, the std distributions are not. Sizes and spacings are drawn to the centimetre.
class Rng {
 public:
  explicit Rng(std::uint32_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(engine_()) / 4294967296.0); }
  double cm(double lo, double hi) { return round_to(uniform(lo, hi), 100.0); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

 private:
  std::mt19937 engine_;
};

// A rectangular notch in a straight wall, in the wall's frame: s runs along the wall in its
// direction of travel (free space on the left), the notch spans [s0, s0 + width]. depth > 0
// cuts outward, away from the free space (a door recess, a side corridor, a lobby); depth < 0
// is a bump into the free space (a pilaster). The notch's own three walls may carry notches,
// each in its own frame: `a` runs from the mouth at s0 outward, `end` across the far end, `b`
// back to the mouth at s0 + width.
struct Notch {
  double s0 = 0.0, width = 0.0, depth = 0.0;
  std::vector<Notch> a, end, b;
  bool free = false;  // its interior is free space (for the pose sampler's boxes)
};

Notch recess(double s0, double width, double depth) { return {s0, width, depth, {}, {}, {}, false}; }
Notch pilaster(double s0, double width, double depth) { return {s0, width, -depth, {}, {}, {}, false}; }
Notch opening(double s0, double width, double depth, std::vector<Notch> a = {}, std::vector<Notch> end = {},
              std::vector<Notch> b = {}) {
  return {s0, width, depth, std::move(a), std::move(end), std::move(b), true};
}

constexpr double kMinSpacing = 0.1;  // metres of plain wall between two notches
constexpr double kMinWall = 0.02;    // shortest wall kept apart from its neighbours by derive (1 cm)

// Appends the outline of the wall from `start` along the unit vector `u` for `length`, with
// `notches` (sorted, disjoint) cut into it: `start` and every vertex before the wall's end.
void append_run(std::vector<V>& out, std::vector<Box>& free, const V& start, const V& u, double length,
                const std::vector<Notch>& notches) {
  const V left(-u.y(), u.x());
  out.push_back(start);
  double last = -kMinSpacing;
  for (const Notch& n : notches) {
    if (!(n.width > 0.0) || n.depth == 0.0 || n.s0 < last + kMinSpacing || n.s0 + n.width > length + 1e-9) {
      throw std::logic_error("environments: the notch at s = " + std::to_string(n.s0) +
                             " overlaps its neighbour or leaves its wall");
    }
    const V out_dir = n.depth > 0.0 ? V(-left) : left;
    const double d = std::abs(n.depth);
    const V p0 = start + n.s0 * u, p1 = p0 + d * out_dir, p2 = p1 + n.width * u;
    append_run(out, free, p0, out_dir, d, n.a);
    append_run(out, free, p1, u, n.width, n.end);
    append_run(out, free, p2, -out_dir, d, n.b);
    out.push_back(start + (n.s0 + n.width) * u);
    if (n.free) free.emplace_back(p0.cwiseMin(p2), p0.cwiseMax(p2));
    last = n.s0 + n.width;
  }
}

// Rounds to the millimetre and drops repeated vertices and straight-through ones (where a
// notch is flush with a corner, or walls of neighbouring notches line up); an outline that
// doubles back or has a wall too short for derive to keep apart is a bug in a table.
std::vector<V> simplify(std::vector<V> v) {
  for (V& p : v) p = mm(p);
  for (bool changed = true; changed && v.size() >= 3;) {
    changed = false;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const V d0 = v[i] - v[(i + v.size() - 1) % v.size()];
      const V d1 = v[(i + 1) % v.size()] - v[i];
      const double cross = d0.x() * d1.y() - d0.y() * d1.x();
      if (d0.norm() > 1e-9 && d1.norm() > 1e-9) {
        if (std::abs(cross) > 1e-9 * d0.norm() * d1.norm()) continue;
        if (d0.dot(d1) < 0.0) {
          throw std::logic_error("environments: outline doubles back at (" + std::to_string(v[i].x()) + ", " +
                                 std::to_string(v[i].y()) + ")");
        }
      }
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
      changed = true;
      break;
    }
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    if ((v[(i + 1) % v.size()] - v[i]).norm() < kMinWall) {
      throw std::logic_error("environments: wall shorter than 2 cm at (" + std::to_string(v[i].x()) + ", " +
                             std::to_string(v[i].y()) + ")");
    }
  }
  return v;
}

double signed_area(const std::vector<V>& v) {
  double a = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const V& p = v[i];
    const V& q = v[(i + 1) % v.size()];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * a;
}

class Builder {
 public:
  explicit Builder(std::string name) : name_(std::move(name)) {}

  // A room: the counter-clockwise outline through `corners`, with notches[k] cut into the edge
  // from corners[k] to corners[k + 1] (free space on the left, so s runs counter-clockwise).
  void room(const std::vector<V>& corners, const std::vector<std::vector<Notch>>& notches = {}) {
    add(corners, notches, true);
  }
  // An obstacle: a clockwise outline, free outside.
  void obstacle(const std::vector<V>& clockwise) { add(clockwise, {}, false); }
  void box_obstacle(const V& lo, const V& hi) { obstacle({lo, V(lo.x(), hi.y()), hi, V(hi.x(), lo.y())}); }
  // A `length` x `width` box centred on c, its length at `degrees` from the x axis.
  void rotated_box_obstacle(const V& c, double length, double width, double degrees) {
    const double t = degrees * std::numbers::pi / 180.0;
    const V h = 0.5 * length * V(std::cos(t), std::sin(t)), k = 0.5 * width * V(-std::sin(t), std::cos(t));
    obstacle({c - h - k, c - h + k, c + h + k, c + h - k});
  }
  void cylinder(const V& c, double r) { cylinders_.push_back({Target::cylinder(mm(c), round_to(r, 1000.0)), {}}); }
  void free_box(const V& lo, const V& hi) { free_.emplace_back(lo, hi); }

  Environment finish(std::string description) {
    FeatureMap map = derive_corners_and_edges({name_, walls_});
    map.features.insert(map.features.end(), cylinders_.begin(), cylinders_.end());
    std::vector<Box> free;  // the main room first, then the openings
    for (const Box& b : free_) free.emplace_back(mm(b.min()), mm(b.max()));
    for (const Box& b : opening_free_) free.emplace_back(mm(b.min()), mm(b.max()));
    return {std::move(map), std::move(free), std::move(description)};
  }

 private:
  void add(const std::vector<V>& corners, const std::vector<std::vector<Notch>>& notches, bool ccw) {
    std::vector<V> v;
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const V a = corners[k], b = corners[(k + 1) % corners.size()];
      append_run(v, opening_free_, a, (b - a).normalized(), (b - a).norm(),
                 k < notches.size() ? notches[k] : std::vector<Notch>{});
    }
    v = simplify(std::move(v));
    if ((signed_area(v) > 0.0) != ccw)
      throw std::logic_error("environments: " + name_ + ": outline has the wrong orientation");
    const std::vector<Feature> walls = polygon_walls(v);
    walls_.insert(walls_.end(), walls.begin(), walls.end());
  }

  std::string name_;
  std::vector<Feature> walls_, cylinders_;
  std::vector<Box> free_, opening_free_;
};

// How door recesses and pilasters are spread along a corridor wall (metres).
struct WallStyle {
  double gap_min, gap_max;            // plain wall before each feature
  double door_min, door_max;          // recess width
  double depth_min, depth_max;        // recess depth
  double pilaster_chance;             // chance that a feature is a pilaster rather than a recess
  double pilaster_min, pilaster_max;  // pilaster width
  double bump_min, bump_max;          // pilaster depth into the corridor
};

// The notches along a wall `length` long: the `fixed` ones (sorted: openings, structural
// pilasters) and, in the stretches between them at least `margin` clear of them and of the
// wall's ends, recesses and pilasters drawn in `style` at irregular spacing.
std::vector<Notch> lay_out(double length, std::vector<Notch> fixed, Rng& rng, const WallStyle& style,
                           double margin = 0.8) {
  std::vector<Notch> out;
  double from = margin;
  const auto fill = [&](double to) {
    for (double s = from;;) {
      s += rng.cm(style.gap_min, style.gap_max);
      const bool bump = rng.chance(style.pilaster_chance);
      const double w = bump ? rng.cm(style.pilaster_min, style.pilaster_max) : rng.cm(style.door_min, style.door_max);
      const double d = bump ? rng.cm(style.bump_min, style.bump_max) : rng.cm(style.depth_min, style.depth_max);
      if (s + w > to) return;
      out.push_back(bump ? pilaster(s, w, d) : recess(s, w, d));
      s += w;
    }
  };
  for (Notch& f : fixed) {
    fill(f.s0 - margin);
    from = f.s0 + f.width + margin;
    out.push_back(std::move(f));
  }
  fill(length - margin);
  return out;
}

// Like lay_out, but at most one door recess in each stretch between the fixed notches (the bays
// between structural pilasters), with probability `chance`, at a random place in the stretch.
std::vector<Notch> lay_out_bays(double length, std::vector<Notch> fixed, Rng& rng, const WallStyle& style,
                                double chance, double margin = 0.5) {
  std::vector<Notch> out;
  double from = margin;
  const auto fill = [&](double to) {
    const double w = rng.cm(style.door_min, style.door_max), d = rng.cm(style.depth_min, style.depth_max);
    const bool door = rng.chance(chance);
    if (door && to - from >= w) out.push_back(recess(from + rng.cm(0.0, to - from - w), w, d));
  };
  for (Notch& f : fixed) {
    fill(f.s0 - margin);
    from = f.s0 + f.width + margin;
    out.push_back(std::move(f));
  }
  fill(length - margin);
  return out;
}

// A side corridor `width` wide and `depth` long at s0, closed at its far end by a door,
// door recesses along both sides.
Notch side_corridor(double s0, double width, double depth, Rng& rng, const WallStyle& style) {
  std::vector<Notch> a = lay_out(depth, {}, rng, style, 1.0);
  std::vector<Notch> b = lay_out(depth, {}, rng, style, 1.0);
  return opening(s0, width, depth, std::move(a), {recess(0.5 * (width - 1.2), 1.2, 0.3)}, std::move(b));
}

}  // namespace

std::vector<std::string> environment_names() {
  return {"box", "museum", "building1", "building5", "lobby7", "infinite_corridor"};
}

Environment make_environment(const std::string& name) {
  using Generator = Environment (*)();
  static const std::pair<const char*, Generator> kGenerators[] = {
      {"box", environments::box},
      {"museum", environments::museum},
      {"building1", environments::building1},
      {"building5", environments::building5},
      {"lobby7", environments::lobby7},
      {"infinite_corridor", environments::infinite_corridor},
  };
  for (const auto& [n, make] : kGenerators)
    if (name == n) return make();
  std::string valid;
  for (const std::string& n : environment_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw ConfigError("unknown environment \"" + name + "\" (valid: " + valid + ")");
}

namespace environments {

Environment box() {
  Builder b("box");
  b.room({V(0, 0), V(1.8, 0), V(1.8, 2.4), V(0, 2.4)});
  b.free_box(V(0, 0), V(1.8, 2.4));
  return b.finish(
      "The plywood box of Figure 1-1 used for first tests: 1.8 m x 2.4 m inside, four walls and four "
      "concave corners. Two-fold symmetric: every pose has a 180-degree twin.");
}

Environment museum() {
  Builder b("museum");
  // Counter-clockwise from the south-west corner; the north-east corner is cut by a 1.1 m
  // diagonal wall. s runs counter-clockwise along each wall.
  b.room({V(0, 0), V(10, 0), V(10, 9.2), V(9.2, 10), V(0, 10)},
         {
             {recess(1.3, 1.8, 0.35)},                              // south: main entrance doors, x 1.3-3.1
             {recess(6.4, 0.9, 0.25)},                              // east: service door, y 6.4-7.3
             {},                                                    // the diagonal
             {pilaster(2.25, 0.5, 0.2), pilaster(5.65, 0.5, 0.2)},  // north: pilasters at x 6.7, 3.3
             {recess(4.6, 2.4, 0.3)},                               // west: display niche, y 3.0-5.4
         });
  b.box_obstacle(V(4.2, 1.0), V(5.8, 1.6));             // long case near the entrance
  b.box_obstacle(V(8.4, 4.1), V(9.0, 5.9));             // wall case, 1 m off the east wall
  b.box_obstacle(V(1.0, 7.8), V(1.8, 8.6));             // square plinth
  b.rotated_box_obstacle(V(5.0, 8.3), 1.4, 0.6, 25.0);  // a case set at an angle
  for (const V& c : {V(3.3, 3.3), V(6.7, 3.3), V(3.3, 6.7), V(6.7, 6.7)}) b.cylinder(c, 0.28);
  b.free_box(V(0, 0), V(10, 10));
  return b.finish(
      "MIT Compton Gallery: a 10 m x 10 m room with four round pillars (r 0.28 m) on a 3.4 m grid, "
      "pilasters on the north wall in line with them, three box-shaped exhibit cases and one set at 25 "
      "degrees, the entrance and a service door as recesses, a display niche in the west wall and a "
      "diagonal north-east corner. The pillar grid is symmetric; the walls and cases break the symmetry.");
}

Environment building1() {
  constexpr double L = 60.0, W = 2.4;
  const WallStyle style{4.2, 8.0, 0.9, 1.8, 0.2, 0.4, 0.2, 0.45, 0.6, 0.15, 0.25};
  Rng south_rng(101), north_rng(102);
  // South wall (x = s): a stair landing alcove 3.0 m wide and 1.6 m deep at x 40.6-43.6.
  std::vector<Notch> south = lay_out(L, {opening(40.6, 3.0, 1.6)}, south_rng, style);
  // North wall (x = 60 - s): a side corridor 2 m wide and 7 m long at x 17-19, a door on each
  // side and one at its end.
  std::vector<Notch> north = lay_out(
      L, {opening(L - 19.0, 2.0, 7.0, {recess(2.0, 0.9, 0.25)}, {recess(0.5, 1.0, 0.2)}, {recess(3.1, 1.2, 0.3)})},
      north_rng, style);
  // East end: a T-junction with a cross corridor 2.6 m wide running 6 m south and 6 m north,
  // a door in its far wall facing down the corridor.
  const double cross = 2.6, stub = 6.0;
  const Notch south_stub = opening(0.0, cross, stub, {recess(1.5, 1.0, 0.3)}, {}, {});
  const Notch north_stub = opening(0.0, cross, stub, {}, {recess(0.8, 1.0, 0.2)}, {recess(1.2, 0.9, 0.3)});
  const Notch east_end = opening(0.0, W, cross, {south_stub}, {recess(0.5, 1.4, 0.3)}, {north_stub});
  Builder b("building1");
  b.room({V(0, 0), V(L, 0), V(L, W), V(0, W)},
         {south, {east_end}, north, {recess(0.5, 1.4, 0.25)}});  // west end: closed, a fire door
  b.free_box(V(0, 0), V(L, W));
  return b.finish(
      "Building 1, 2nd floor: 60 m of corridor 2.4 m wide, closed at the west end by a fire door and "
      "meeting a 2.6 m cross corridor (6 m each way) in a T at the east end. Door recesses 0.9-1.8 m wide "
      "and 0.2-0.4 m deep and square pilasters 0.45-0.6 m wide at irregular spacing on both sides (fixed "
      "seeds), a 2 m side corridor 7 m long to the north at x 17-19 and a stair landing alcove to the "
      "south at x 40.6-43.6. No free-standing columns.");
}

Environment building5() {
  constexpr double L = 62.0, W = 2.9;
  const WallStyle style{4.0, 9.0, 0.9, 1.5, 0.2, 0.35, 0.0, 0.0, 0.0, 0.0, 0.0};
  Rng south_rng(501), north_rng(502), side_rng(503);
  // South wall (x = s): structural pilasters 0.55 m wide and 0.3 m deep at the 7.6 m bays
  // (centres x = 3.5 + 7.6 k) except where an opening is, a door in most bays; a side
  // corridor 2.2 m wide and 8 m long at x 14-16.2; an alcove 3.5 m wide and 2.2 m deep at
  // x 46.5-50 with a column in it.
  const Notch side = side_corridor(14.0, 2.2, 8.0, side_rng, style);
  const Notch alcove = opening(46.5, 3.5, 2.2);
  std::vector<Notch> fixed;
  for (int k = 0; k < 8; ++k) {
    const double s0 = 3.5 + 7.6 * k - 0.275, s1 = s0 + 0.55;
    const bool clear_side = s1 + 1.0 < side.s0 || s0 > side.s0 + side.width + 1.0;
    const bool clear_alcove = s1 + 1.0 < alcove.s0 || s0 > alcove.s0 + alcove.width + 1.0;
    if (clear_side && clear_alcove) fixed.push_back(pilaster(s0, 0.55, 0.3));
  }
  for (const Notch* n : {&side, &alcove}) {
    auto at = fixed.begin();
    while (at != fixed.end() && at->s0 < n->s0) ++at;
    fixed.insert(at, *n);
  }
  std::vector<Notch> south = lay_out_bays(L, fixed, south_rng, style, 0.6);
  // North wall (x = 62 - s): a lounge 6 m wide and 2.6 m deep at x 28-34 with a door in its
  // back wall and two columns standing in it; door recesses elsewhere, no pilasters.
  std::vector<Notch> north =
      lay_out(L, {opening(L - 34.0, 6.0, 2.6, {}, {recess(2.0, 1.6, 0.3)}, {})}, north_rng, style);
  Builder b("building5");
  b.room({V(0, 0), V(L, 0), V(L, W), V(0, W)},
         {
             south,
             {opening(0.6, 1.6, 4.0, {}, {recess(0.35, 0.9, 0.2)}, {})},  // east end: stair passage
             north,
             {recess(0.55, 1.8, 0.3)},  // west end: closed, double doors
         });
  b.cylinder(V(48.25, -1.1), 0.3);  // the alcove's column
  b.cylinder(V(30.0, 3.8), 0.3);    // the lounge's columns
  b.cylinder(V(32.0, 3.8), 0.3);
  b.free_box(V(0, 0), V(L, W));
  return b.finish(
      "Building 5, 2nd floor: 62 m of corridor 2.9 m wide, closed at the west end by double doors and "
      "ending at the east in a 1.6 m passage to a stair. Structural pilasters (0.55 m x 0.3 m) every 7.6 m "
      "along the south wall, door recesses 0.9-1.5 m wide and 0.2-0.35 m deep between them and along the "
      "north wall (fixed seeds), a 2.2 m side corridor 8 m long to the south at x 14-16.2, an alcove with a "
      "round column at x 46.5-50 and a lounge 6 m x 2.6 m with two round columns to the north at x 28-34. "
      "Wider, more regular and with more columns than building 1.");
}

Environment lobby7() {
  constexpr double X = 20.0, Y = 25.0;
  const WallStyle style{1.5, 3.5, 0.9, 1.5, 0.25, 0.35, 0.0, 0.0, 0.0, 0.0, 0.0};
  Rng rng(707);
  Builder b("lobby7");
  const Notch south_corridor = side_corridor(12.0, 2.4, 6.0, rng, style);
  b.room({V(0, 0), V(X, 0), V(X, Y), V(0, Y)},
         {
             // South (x = s): a door at x 3-4.6; a corridor stub 2.4 m wide, 6 m long at x 12-14.4.
             {recess(3.0, 1.6, 0.3), south_corridor},
             // East (y = s): a stair alcove at y 3-6; the Infinite Corridor, 3 m wide at y 11-14,
             // modelled for 8 m with three doors.
             {opening(3.0, 3.0, 2.5),
              opening(11.0, 3.0, 8.0, {recess(2.5, 1.2, 0.3), recess(5.5, 1.0, 0.3)}, {}, {recess(1.5, 1.4, 0.3)})},
             // North (x = 20 - s): an elevator alcove at x 13-15.2; a corridor stub 2.4 m wide and
             // 6 m long at x 4-6.4.
             {opening(4.8, 2.2, 1.2), opening(13.6, 2.4, 6.0, {recess(1.8, 1.0, 0.3)}, {}, {recess(3.0, 1.2, 0.3)})},
             // West (y = 25 - s): the Massachusetts Avenue entrance, three vestibules 2 m wide and
             // 1.5 m deep at y 8.5-10.5, 11.5-13.5 and 14.5-16.5.
             {opening(8.5, 2.0, 1.5), opening(11.5, 2.0, 1.5), opening(14.5, 2.0, 1.5)},
         });
  for (const double x : {5.0, 15.0})
    for (const double y : {5.0, 10.0, 15.0, 20.0}) b.cylinder(V(x, y), 0.45);
  b.free_box(V(0, 0), V(X, Y));
  return b.finish(
      "Lobby 7: a 20 m x 25 m hall with two rows of four round columns (r 0.45 m, rows 10 m apart, 5 m "
      "bays), the Massachusetts Avenue entrance as three vestibules in the west wall, the Infinite Corridor "
      "leaving east (3 m wide, 8 m modelled), corridor stubs north and south, a stair alcove and an elevator "
      "alcove. The column grid is symmetric; the openings are not.");
}

Environment infinite_corridor() {
  constexpr double L = 250.0, W = 3.0;
  const WallStyle style{3.4, 7.5, 1.0, 1.8, 0.25, 0.4, 0.15, 0.5, 0.6, 0.2, 0.3};
  Rng south_rng(701), north_rng(702), side_rng(703);
  const auto corridor = [&](double s0, double width, double depth) {
    return side_corridor(s0, width, depth, side_rng, style);
  };
  // South side (x = s).
  std::vector<Notch> south_fixed;
  // Lobby 7, south half: x 0-20, 9 m deep; a vestibule of the Massachusetts Avenue entrance in
  // its west wall; the corridor into building 5 leaves its south wall at x 3-5.6 for 20 m.
  south_fixed.push_back(opening(0.0, 20.0, 9.0, {opening(2.0, 2.4, 1.5)}, {corridor(3.0, 2.6, 20.0)}, {}));
  south_fixed.push_back(corridor(48.0, 3.0, 30.0));  // building 1, x 48-51
  // Lobby 10 (under the Great Dome), south half: x 95-118, 5 m deep, the Killian Court entrance
  // as a vestibule 4 m wide in its south wall.
  south_fixed.push_back(opening(95.0, 23.0, 5.0, {}, {opening(9.5, 4.0, 2.0)}, {}));
  south_fixed.push_back(corridor(135.0, 3.0, 30.0));  // building 2, x 135-138
  south_fixed.push_back(corridor(205.0, 2.4, 10.0));  // building 8's south wing, x 205-207.4
  // North side (x = 250 - s), from the east.
  std::vector<Notch> north_fixed;
  north_fixed.push_back(opening(50.0, 10.0, 2.5));    // elevator lobby in building 8, x 190-200
  north_fixed.push_back(corridor(97.4, 2.6, 15.0));   // building 6, x 150-152.6
  north_fixed.push_back(opening(134.0, 19.0, 4.0));   // Lobby 10, north half: x 97-116, 4 m deep
  north_fixed.push_back(corridor(187.6, 2.4, 12.0));  // building 3's north wing, x 60-62.4
  north_fixed.push_back(corridor(220.6, 2.4, 8.0));   // building 11, x 27-29.4
  // Lobby 7, north half: x 0-20, 10 m deep; a stair alcove in its north wall at x 8-11 and a
  // second entrance vestibule in its west wall.
  north_fixed.push_back(opening(230.0, 20.0, 10.0, {}, {opening(9.0, 3.0, 2.5)}, {opening(4.6, 2.4, 1.5)}));
  std::vector<Notch> south = lay_out(L, std::move(south_fixed), south_rng, style);
  std::vector<Notch> north = lay_out(L, std::move(north_fixed), north_rng, style);
  // East end: a T-junction with a 3 m cross corridor, 8 m each way (towards buildings 6 and 16,
  // not modelled further).
  const Notch east_end =
      opening(0.0, W, 3.0, {corridor(0.0, 3.0, 8.0)}, {recess(0.9, 1.2, 0.3)}, {corridor(0.0, 3.0, 8.0)});
  Builder b("infinite_corridor");
  b.room({V(0, 0), V(L, 0), V(L, W), V(0, W)}, {south, {east_end}, north, {}});
  for (const double x : {5.0, 10.0, 15.0})
    for (const double y : {-5.0, 8.0}) b.cylinder(V(x, y), 0.45);  // Lobby 7's columns
  for (const double x : {101.0, 112.0})
    for (const double y : {-2.5, 5.0}) b.cylinder(V(x, y), 0.5);  // Lobby 10's columns
  b.free_box(V(0, 0), V(L, W));
  return b.finish(
      "A coarse, schematic 2nd floor of MIT buildings 1 to 11: the Infinite Corridor (3 m wide, 250 m) "
      "from Lobby 7 (x 0-20, 20 m x 22 m, six columns) through building 3, Lobby 10 (x 95-118, wider, four "
      "columns, the Killian Court entrance) and building 4 to building 8, ending in a T-junction; cross "
      "corridors into buildings 5 (20 m), 1 and 2 (30 m each), 11, 3's north wing, 6 and 8's south wing; "
      "door recesses and pilasters every 4.5-9 m (fixed seeds). Topology and distances are rough, like the "
      "thesis's model from architectural drawings; not surveyed.");
}

}  // namespace environments
}  // namespace echoloc
