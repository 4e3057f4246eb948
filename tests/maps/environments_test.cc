// The six thesis environments (maps/environments.h): valid maps, the documented sizes and feature
// counts, simple wall polygons, free boxes in free space, and the shipped JSON files up to date.
#include "maps/environments.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/errors.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;

const std::string kShipped = std::string(ECHOLOC_SOURCE_DIR) + "/maps/environments/";

// Each environment generated once for the whole suite.
const Environment& env(const std::string& name) {
  static std::map<std::string, Environment> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, make_environment(name)).first;
  return it->second;
}

struct Counts {
  int planes = 0, corners = 0, edges = 0, cylinders = 0;
};

Counts count(const FeatureMap& m) {
  Counts c;
  for (const Feature& f : m.features) {
    switch (f.target.type) {
      case TargetType::Plane:
        ++c.planes;
        break;
      case TargetType::Corner:
        ++c.corners;
        break;
      case TargetType::Edge:
        ++c.edges;
        break;
      case TargetType::Cylinder:
        ++c.cylinders;
        break;
    }
  }
  return c;
}

std::vector<Target> planes(const FeatureMap& m) {
  std::vector<Target> out;
  for (const Feature& f : m.features)
    if (f.target.type == TargetType::Plane) out.push_back(f.target);
  return out;
}

std::vector<Target> cylinders(const FeatureMap& m) {
  std::vector<Target> out;
  for (const Feature& f : m.features)
    if (f.target.type == TargetType::Cylinder) out.push_back(f.target);
  return out;
}

// Everything in the map: wall endpoints, points, cylinders with their radius.
Eigen::AlignedBox2d bounds(const FeatureMap& m) {
  Eigen::AlignedBox2d box;
  for (const Feature& f : m.features) {
    const Target& t = f.target;
    box.extend(t.a);
    if (t.type == TargetType::Plane) box.extend(t.b);
    if (t.type == TargetType::Cylinder) {
      box.extend(t.a + V(t.radius, t.radius));
      box.extend(t.a - V(t.radius, t.radius));
    }
  }
  return box;
}

double cross(const V& u, const V& v) { return u.x() * v.y() - u.y() * v.x(); }

// Whether the segments ab and cd cross at a point inside both (not at an endpoint).
bool properly_cross(const V& a, const V& b, const V& c, const V& d) {
  const double o1 = cross(b - a, c - a), o2 = cross(b - a, d - a);
  const double o3 = cross(d - c, a - c), o4 = cross(d - c, b - c);
  return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

double point_segment(const V& p, const V& a, const V& b) {
  const V ab = b - a;
  const double u = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + u * ab - p).norm();
}

double segment_distance(const V& a, const V& b, const V& c, const V& d) {
  if (properly_cross(a, b, c, d)) return 0.0;
  return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b), point_segment(d, a, b)});
}

// Inside the outer wall polygon and outside every obstacle polygon (ray-crossing parity over
// all walls) and outside every cylinder.
bool in_free_space(const FeatureMap& m, const V& p) {
  int crossings = 0;
  for (const Target& t : planes(m)) {
    if ((t.a.y() > p.y()) != (t.b.y() > p.y())) {
      const double x = t.a.x() + (p.y() - t.a.y()) * (t.b.x() - t.a.x()) / (t.b.y() - t.a.y());
      if (x > p.x()) ++crossings;
    }
  }
  if (crossings % 2 == 0) return false;
  for (const Target& c : cylinders(m))
    if ((p - c.a).norm() <= c.radius) return false;
  return true;
}

double clearance(const FeatureMap& m, const V& p) {
  double d = 1e9;
  for (const Feature& f : m.features) {
    const Target& t = f.target;
    if (t.type == TargetType::Plane) d = std::min(d, point_segment(p, t.a, t.b));
    if (t.type == TargetType::Cylinder) d = std::min(d, (p - t.a).norm() - t.radius);
  }
  return d;
}

class EnvironmentTest : public ::testing::TestWithParam<std::string> {};

TEST_P(EnvironmentTest, IsNamedAndDescribed) {
  const Environment& e = env(GetParam());
  EXPECT_EQ(e.map.name, GetParam());
  EXPECT_GT(e.description.size(), 40u);
  EXPECT_FALSE(e.free.empty());
}

TEST_P(EnvironmentTest, RoundTripsThroughJson) {
  const FeatureMap& m = env(GetParam()).map;
  const std::string text = to_json(m);
  FeatureMap back;
  ASSERT_NO_THROW(back = parse_map(text, GetParam() + ".json"));  // validation: no zero-length or duplicate planes
  EXPECT_EQ(back.name, m.name);
  EXPECT_EQ(back.features.size(), m.features.size());
  EXPECT_TRUE(to_json(back) == text);
  EXPECT_NO_THROW(make_scene(back));
}

TEST_P(EnvironmentTest, IsDeterministic) {
  EXPECT_TRUE(to_json(make_environment(GetParam()).map) == to_json(env(GetParam()).map));
}

TEST_P(EnvironmentTest, ShippedJsonMatchesTheGenerator) {
  const std::string path = kShipped + GetParam() + ".json";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << "missing " << path;
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(text.str() == to_json(env(GetParam()).map))
      << path << " is out of date: regenerate it with `echoloc map make --env " << GetParam() << " --out " << path
      << "`";
  EXPECT_NO_THROW(read_map(path));
}

struct Expected {
  double width_min, width_max, height_min, height_max;  // bounding box (m)
  int features_min, features_max;
  int cylinders_min, cylinders_max;
};

const std::map<std::string, Expected>& expected() {
  static const std::map<std::string, Expected> table = {
      {"box", {1.8, 1.8, 2.4, 2.4, 8, 8, 0, 0}},
      {"museum", {10.0, 11.0, 10.0, 11.0, 60, 120, 4, 6}},
      {"building1", {58.0, 66.0, 10.0, 20.0, 170, 240, 0, 0}},
      {"building5", {58.0, 68.0, 10.0, 20.0, 170, 240, 1, 6}},
      {"lobby7", {20.0, 32.0, 25.0, 40.0, 100, 200, 8, 12}},
      {"infinite_corridor", {245.0, 260.0, 30.0, 60.0, 700, 950, 6, 16}},
  };
  return table;
}

TEST_P(EnvironmentTest, HasTheDocumentedSizeAndFeatureCount) {
  const FeatureMap& m = env(GetParam()).map;
  const Expected& x = expected().at(GetParam());
  const V size = bounds(m).sizes();
  EXPECT_GE(size.x(), x.width_min - 1e-9);
  EXPECT_LE(size.x(), x.width_max + 1e-9);
  EXPECT_GE(size.y(), x.height_min - 1e-9);
  EXPECT_LE(size.y(), x.height_max + 1e-9);
  const int n = static_cast<int>(m.features.size());
  EXPECT_GE(n, x.features_min);
  EXPECT_LE(n, x.features_max);
  const Counts c = count(m);
  EXPECT_GE(c.cylinders, x.cylinders_min);
  EXPECT_LE(c.cylinders, x.cylinders_max);
  EXPECT_GT(c.corners, 0);
}

TEST_P(EnvironmentTest, WallsAreOneSidedAndDoNotCross) {
  const std::vector<Target> w = planes(env(GetParam()).map);
  for (const Target& t : w) EXPECT_EQ(t.free_side, FreeSide::Left);
  int bad = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    for (std::size_t j = i + 1; j < w.size(); ++j) {
      const Target &p = w[i], &q = w[j];
      if (properly_cross(p.a, p.b, q.a, q.b)) {
        ADD_FAILURE() << "walls " << i << " and " << j << " cross";
        ++bad;
        continue;
      }
      // Walls meeting end to end (polygon neighbours) must not fold onto each other.
      const bool shared = p.a == q.a || p.a == q.b || p.b == q.a || p.b == q.b;
      if (shared) {
        const V o = (p.a == q.a || p.a == q.b) ? p.a : p.b;
        const V u = (p.a == o ? p.b : p.a) - o, v = (q.a == o ? q.b : q.a) - o;
        if (std::abs(cross(u, v)) < 1e-9 * u.norm() * v.norm() && u.dot(v) > 0) {
          ADD_FAILURE() << "walls " << i << " and " << j << " overlap";
          ++bad;
        }
        continue;
      }
      // Other walls stay clear of each other by more than the 1 cm junction tolerance of
      // derive, so no wall touches another and no two corners merge.
      if (segment_distance(p.a, p.b, q.a, q.b) < 0.02) {
        ADD_FAILURE() << "walls " << i << " and " << j << " touch";
        ++bad;
      }
      if (bad > 10) return;
    }
  }
}

// The polygons are closed, with no straight-through vertices: every vertex is the end of two
// walls and gets exactly one derived corner or edge.
TEST_P(EnvironmentTest, EveryVertexIsACornerOrAnEdge) {
  const FeatureMap& m = env(GetParam()).map;
  const Counts c = count(m);
  EXPECT_EQ(c.corners + c.edges, c.planes);
  std::vector<V> points;
  for (const Feature& f : m.features)
    if (f.target.is_point()) points.push_back(f.target.a);
  const std::vector<Target> w = planes(m);
  for (const Target& t : w) {
    EXPECT_EQ(std::count_if(points.begin(), points.end(), [&](const V& p) { return (p - t.a).norm() < 1e-6; }), 1);
    EXPECT_EQ(std::count_if(w.begin(), w.end(), [&](const Target& o) { return o.b == t.a; }), 1);
  }
}

TEST_P(EnvironmentTest, CylindersStandInFreeSpace) {
  const FeatureMap& m = env(GetParam()).map;
  const std::vector<Target> cyl = cylinders(m);
  for (std::size_t i = 0; i < cyl.size(); ++i) {
    const Target& c = cyl[i];
    EXPECT_GT(c.radius, 0.2);
    EXPECT_LT(c.radius, 0.6);
    for (const Target& w : planes(m)) EXPECT_GT(point_segment(c.a, w.a, w.b), c.radius + 0.04) << "cylinder " << i;
    for (std::size_t j = i + 1; j < cyl.size(); ++j) EXPECT_GT((c.a - cyl[j].a).norm(), c.radius + cyl[j].radius + 0.5);
    // Outside the walls' polygon a cylinder would be hidden; test a point just off its surface.
    EXPECT_TRUE(in_free_space(m, c.a + V(c.radius + 0.02, 0.0))) << "cylinder " << i;
  }
}

TEST_P(EnvironmentTest, FreeBoxesLieInsideTheMapAndHoldFreeSpace) {
  const Environment& e = env(GetParam());
  const Eigen::AlignedBox2d all = bounds(e.map);
  for (std::size_t k = 0; k < e.free.size(); ++k) {
    const Eigen::AlignedBox2d& b = e.free[k];
    EXPECT_GT(b.volume(), 0.5) << "box " << k;
    EXPECT_TRUE(all.contains(b)) << "box " << k;
    // Some of a 9 x 9 grid over the box is free and clear of walls by a robot's radius.
    int good = 0;
    for (int i = 1; i <= 9; ++i) {
      for (int j = 1; j <= 9; ++j) {
        const V p = b.min() + b.sizes().cwiseProduct(V(i / 10.0, j / 10.0));
        if (in_free_space(e.map, p) && clearance(e.map, p) >= 0.3) ++good;
      }
    }
    EXPECT_GE(good, 10) << "box " << k << " [" << b.min().transpose() << "] - [" << b.max().transpose() << "]";
  }
  // The first box is the main room or corridor: its centre is free.
  EXPECT_TRUE(in_free_space(e.map, e.free.front().center()));
}

INSTANTIATE_TEST_SUITE_P(All, EnvironmentTest, ::testing::ValuesIn(environment_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(Environments, NamesAreTheSixOfTheThesis) {
  const std::vector<std::string> names = environment_names();
  EXPECT_EQ(names,
            (std::vector<std::string>{"box", "museum", "building1", "building5", "lobby7", "infinite_corridor"}));
  for (const std::string& n : names) EXPECT_EQ(make_environment(n).map.name, n);
}

TEST(Environments, UnknownNameIsAConfigErrorListingTheValidNames) {
  try {
    make_environment("building2");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("building2"), std::string::npos) << what;
    for (const std::string& n : environment_names()) EXPECT_NE(what.find(n), std::string::npos) << what;
  }
}

TEST(Environments, PerEnvironmentFunctionsMatchTheNamedOnes) {
  EXPECT_TRUE(to_json(environments::box().map) == to_json(env("box").map));
  EXPECT_TRUE(to_json(environments::museum().map) == to_json(env("museum").map));
  EXPECT_TRUE(to_json(environments::building1().map) == to_json(env("building1").map));
  EXPECT_TRUE(to_json(environments::building5().map) == to_json(env("building5").map));
  EXPECT_TRUE(to_json(environments::lobby7().map) == to_json(env("lobby7").map));
  EXPECT_TRUE(to_json(environments::infinite_corridor().map) == to_json(env("infinite_corridor").map));
}

TEST(Environments, BoxIsTheThesisBox) {
  const FeatureMap& m = env("box").map;
  const Counts c = count(m);
  EXPECT_EQ(c.planes, 4);
  EXPECT_EQ(c.corners, 4);
  EXPECT_EQ(c.edges, 0);
  EXPECT_TRUE(bounds(m).isApprox(Eigen::AlignedBox2d(V(0, 0), V(1.8, 2.4))));
}

TEST(Environments, MuseumIsAsymmetric) {
  // Mirror images of the walls about the room's centre lines are not all walls of the map.
  const std::vector<Target> w = planes(env("museum").map);
  for (const auto& mirror :
       {+[](const V& p) { return V(10.0 - p.x(), p.y()); }, +[](const V& p) { return V(p.x(), 10.0 - p.y()); },
        +[](const V& p) { return V(10.0 - p.x(), 10.0 - p.y()); }}) {
    int matched = 0;
    for (const Target& t : w) {
      const V a = mirror(t.a), b = mirror(t.b);
      matched += std::any_of(w.begin(), w.end(), [&](const Target& o) {
        return ((o.a - a).norm() < 1e-6 && (o.b - b).norm() < 1e-6) ||
               ((o.a - b).norm() < 1e-6 && (o.b - a).norm() < 1e-6);
      });
    }
    EXPECT_LT(matched, static_cast<int>(w.size()) / 2);
  }
}

TEST(Environments, Building1AndBuilding5Differ) {
  FeatureMap b1 = env("building1").map, b5 = env("building5").map;
  b1.name = b5.name = "";
  EXPECT_FALSE(to_json(b1) == to_json(b5));
  // Different corridors: widths (the main free box) and layouts.
  const double w1 = env("building1").free.front().sizes().y(), w5 = env("building5").free.front().sizes().y();
  EXPECT_GT(std::abs(w1 - w5), 0.3);
  std::set<std::pair<double, double>> p1, p5;
  for (const Target& t : planes(b1)) p1.insert({t.a.x(), t.a.y()});
  for (const Target& t : planes(b5)) p5.insert({t.a.x(), t.a.y()});
  std::vector<std::pair<double, double>> common;
  std::set_intersection(p1.begin(), p1.end(), p5.begin(), p5.end(), std::back_inserter(common));
  EXPECT_LT(common.size(), p1.size() / 10);
}

TEST(Environments, CorridorsHaveRecessesOnBothSides) {
  // Door recesses 0.2-0.4 m deep behind both corridor walls, as in the thesis's buildings.
  for (const std::string name : {"building1", "building5", "infinite_corridor"}) {
    const Environment& e = env(name);
    const Eigen::AlignedBox2d main = e.free.front();  // the corridor itself
    int below = 0, above = 0;
    for (const Target& t : planes(e.map)) {
      if (t.a.y() != t.b.y() || std::min(t.a.x(), t.b.x()) < main.min().x() ||
          std::max(t.a.x(), t.b.x()) > main.max().x())
        continue;
      const double under = main.min().y() - t.a.y(), over = t.a.y() - main.max().y();
      if (under >= 0.19 && under <= 0.41 && std::abs(t.b.x() - t.a.x()) >= 0.89) ++below;
      if (over >= 0.19 && over <= 0.41 && std::abs(t.b.x() - t.a.x()) >= 0.89) ++above;
    }
    EXPECT_GE(below, 4) << name;
    EXPECT_GE(above, 4) << name;
  }
}

}  // namespace
}  // namespace echoloc
