#include "data/simulator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "data/rings.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
constexpr double kDeg = std::numbers::pi / 180.0;

// A ring of one sensor at the robot's origin looking forward: the robot pose is the sensor pose.
const std::vector<Pose2> kOne{{0.0, 0.0, 0.0}};

// Noise-free, loss-free: the measurement model alone.
SimulatorConfig exact() {
  SimulatorConfig c;
  c.range_sigma = 0.0;
  c.dropout = 0.0;
  return c;
}

SimulatedEcho one(const Simulator& sim, const Pose2& sensor, std::mt19937_64& rng) {
  return sim.scan_detailed(kOne, sensor, rng)[0];
}

SimulatedEcho one(const Simulator& sim, const Pose2& sensor) {
  std::mt19937_64 rng(1);
  return one(sim, sensor, rng);
}

// A wall along x = 3 from y = -5 to 5, reflecting on both faces.
Scene wall_scene() { return Scene({Target::plane(V(3, -5), V(3, 5))}); }

TEST(Simulator, DefaultConfigIsTheIdealOneWithNewEffectsOff) {
  const SimulatorConfig c, ideal = SimulatorConfig::ideal();
  EXPECT_EQ(c.model.beta, ideal.model.beta);
  EXPECT_EQ(c.range_sigma, 0.01);
  EXPECT_EQ(c.range_sigma_per_metre, 0.0);
  EXPECT_EQ(c.dropout, 0.05);
  EXPECT_EQ(c.multipath.probability, 0.0);
  EXPECT_EQ(c.crosstalk.probability, 0.0);
  EXPECT_TRUE(c.clutter.empty());
  for (TargetType t : {TargetType::Plane, TargetType::Corner, TargetType::Edge, TargetType::Cylinder}) {
    EXPECT_EQ(c.model_for(t).beta, c.model.beta);
    EXPECT_EQ(c.model_for(t).max_range, c.model.max_range);
    EXPECT_EQ(c.response(t).miss, 0.0);
  }
}

TEST(Simulator, PlaneReturnIsThePerpendicularRangeWithinTheCone) {
  const Simulator sim(wall_scene(), exact());
  for (double off : {0.0, 5.0, -10.0, 14.0}) {
    SCOPED_TRACE(off);
    const SimulatedEcho e = one(sim, {0.5, 1.0, off * kDeg});
    ASSERT_TRUE(e.range);
    EXPECT_NEAR(*e.range, 2.5, 1e-12);  // perpendicular, not along the tilted axis
    EXPECT_EQ(e.kind, EchoKind::Direct);
    EXPECT_EQ(e.target, 0);
  }
  EXPECT_FALSE(one(sim, {0.5, 1.0, 16.0 * kDeg}).range);  // outside the 30 degree cone
  // first_echo agrees.
  const auto p = first_echo(sim.scene(), {0.5, 1.0, 5.0 * kDeg}, sim.config().model);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->range, 2.5, 1e-12);
}

TEST(Simulator, RangeLimitsAndNothingToHear) {
  SimulatorConfig c = exact();
  c.model.max_range = 2.0;
  const Simulator sim(wall_scene(), c);
  EXPECT_FALSE(one(sim, {0.5, 0.0, 0.0}).range);  // 2.5 m > max_range
  EXPECT_TRUE(one(sim, {1.5, 0.0, 0.0}).range);
  EXPECT_FALSE(one(sim, {2.9, 0.0, 0.0}).range);               // 0.1 m < min_range 0.15
  EXPECT_FALSE(one(sim, {1.5, 0.0, std::numbers::pi}).range);  // looking away: nothing reflects back
}

TEST(Simulator, WallHiddenBehindAPillarGivesNoReturn) {
  // The perpendicular from the sensor to the wall passes through the pillar.
  const Scene scene({Target::plane(V(3, -5), V(3, 5)), Target::cylinder(V(1.5, 0.1), 0.15)});
  const Simulator heard(scene, exact());
  const SimulatedEcho e = one(heard, {0, 0, 0});
  ASSERT_TRUE(e.range);
  EXPECT_EQ(e.target, 1);  // the pillar's echo, never the wall's
  EXPECT_NEAR(*e.range, V(1.5, 0.1).norm() - 0.15, 1e-12);
  // A silent pillar (never heard) still hides the wall.
  SimulatorConfig c = exact();
  c.cylinder.miss = 1.0;
  EXPECT_FALSE(one(Simulator(scene, c), {0, 0, 0}).range);
  // Without the pillar, the wall answers.
  EXPECT_NEAR(*one(Simulator(wall_scene(), exact()), {0, 0, 0}).range, 3.0, 1e-12);
}

TEST(Simulator, CornerOutsideItsWedgeGivesNone) {
  // Two one-sided walls meeting at the origin; the corner is seen from the quadrant x, y > 0.
  const Scene scene({Target::plane(V(0, 2), V(0, 0), FreeSide::Left), Target::plane(V(0, 0), V(2, 0), FreeSide::Left),
                     Target::corner(V(0, 0))});
  const Simulator sim(scene, exact());
  const SimulatedEcho inside = one(sim, {1, 1, -135 * kDeg});
  ASSERT_TRUE(inside.range);
  EXPECT_EQ(inside.target, 2);
  EXPECT_NEAR(*inside.range, std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(one(sim, {-1, -1, 45 * kDeg}).range);  // behind the corner
  EXPECT_FALSE(one(sim, {-1, 0.5, 0 * kDeg}).range);  // behind a wall, facing it
}

// The largest angle off the perpendicular (degrees) at which target `index`, at `at`, is heard
// from `from`.
double heard_half_width(const Simulator& sim, int index, const V& at, const V& from) {
  const V d = at - from;
  const double bearing = std::atan2(d.y(), d.x());
  double widest = -1.0;
  for (double off = 0.0; off <= 40.0; off += 0.25)
    for (double sign : {-1.0, 1.0}) {
      const SimulatedEcho e = one(sim, {from.x(), from.y(), bearing + sign * off * kDeg});
      if (e.range && e.target == index) widest = std::max(widest, off);
    }
  return widest;
}

TEST(Simulator, EdgeIsHeardOverANarrowerConeThanAPlane) {
  SimulatorConfig c = SimulatorConfig::realistic();
  c.range_sigma = c.range_sigma_per_metre = c.dropout = c.multipath.probability = c.crosstalk.probability = 0.0;
  c.edge.miss = 0.0;
  // The plane, 2 m away.
  const double plane = heard_half_width(Simulator(wall_scene(), c), 0, V(3, 0), V(1, 0));
  // A box's convex edge (target 6), 2 m away along its diagonal (its faces are off-segment
  // from there).
  const Scene box(furniture_box(V(0, 0), V(1, 1)));
  const V corner(0.5, 0.5), from = corner + std::sqrt(2.0) * V(1, 1);
  ASSERT_EQ(box.targets()[6].a, corner);
  const double edge = heard_half_width(Simulator(box, c), 6, corner, from);
  EXPECT_NEAR(plane, 15.0, 0.3);
  EXPECT_NEAR(edge, 7.5, 0.3);
  EXPECT_LT(edge, plane);
}

TEST(Simulator, EdgesAreMissedWithTheirProbability) {
  SimulatorConfig c = exact();
  c.edge.miss = 0.3;
  c.edge.beta = 15.0 * kDeg;  // the box's other edges stay out of the cone
  const Scene box(furniture_box(V(0, 0), V(1, 1)));
  const Simulator sim(box, c);
  std::mt19937_64 rng(5);
  const int n = 20000;
  int heard = 0;
  for (int k = 0; k < n; ++k) heard += one(sim, {2, 2, -135 * kDeg}, rng).range.has_value();
  EXPECT_NEAR(static_cast<double>(heard) / n, 0.7, 0.015);
}

TEST(Simulator, NoiseHasZeroMeanAndSigmaGrowingWithRange) {
  SimulatorConfig c;
  c.range_sigma = 0.01;
  c.range_sigma_per_metre = 0.02;
  c.dropout = 0.0;
  const Simulator sim(wall_scene(), c);
  for (double range : {1.0, 4.0}) {
    SCOPED_TRACE(range);
    std::mt19937_64 rng(77);
    const int n = 20000;
    double sum = 0.0, sq = 0.0;
    for (int k = 0; k < n; ++k) {
      const SimulatedEcho e = one(sim, {3.0 - range, 0.0, 0.0}, rng);
      ASSERT_TRUE(e.range);
      const double err = *e.range - range;
      sum += err;
      sq += err * err;
    }
    const double sigma = 0.01 + 0.02 * range;
    const double mean = sum / n, sd = std::sqrt(sq / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(n));
    EXPECT_NEAR(sd, sigma, 0.1 * sigma);
  }
}

TEST(Simulator, DropoutFrequencyAsConfigured) {
  SimulatorConfig c = exact();
  c.dropout = 0.2;
  const Simulator sim(wall_scene(), c);
  std::mt19937_64 rng(3);
  const int n = 20000;
  int lost = 0;
  for (int k = 0; k < n; ++k) {
    const SimulatedEcho e = one(sim, {1, 0, 0}, rng);
    lost += !e.range;
    EXPECT_EQ(e.dropped, !e.range);
  }
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.2, 0.015);
}

TEST(Simulator, SameSeedSameScanDifferentSeedDifferent) {
  const testing::TestScene ts = testing::l_room();
  const Scene scene = make_scene(ts.map);
  SimulatorConfig c = SimulatorConfig::realistic();
  std::mt19937_64 people_rng(9);
  c.clutter = scatter_people(5, ts.free, people_rng, &scene);
  const Simulator sim(scene, c);
  const std::vector<Pose2> ring = ring_b21();
  auto scans = [&](unsigned seed) {
    std::mt19937_64 rng(seed);
    std::vector<std::vector<std::optional<double>>> out;
    for (int k = 0; k < 20; ++k) out.push_back(sim.scan(ring, testing::random_pose(ts, rng), rng));
    return out;
  };
  EXPECT_EQ(scans(4), scans(4));
  EXPECT_NE(scans(4), scans(5));
}

TEST(Simulator, EachSensorDrawsOneNumberWhateverTheGeometry) {
  // Changing what one sensor sees changes neither the others' ranges nor the generator's state.
  const Scene room = make_scene(testing::rectangle_room().map);
  std::vector<Target> with_pillar = room.targets();
  with_pillar.push_back(Target::cylinder(V(3.5, 1.75), 0.2));  // right ahead of sensor 0 only
  const Scene pillar(with_pillar);
  SimulatorConfig c = SimulatorConfig::realistic();
  c.multipath.probability = c.crosstalk.probability = 0.0;  // crosstalk would couple the sensors
  const std::vector<Pose2> ring = ring_b21();
  const Pose2 robot{2.5, 1.75, 0.0};
  std::mt19937_64 a(42), b(42);
  const auto ra = Simulator(room, c).scan_detailed(ring, robot, a);
  const auto rb = Simulator(pillar, c).scan_detailed(ring, robot, b);
  EXPECT_EQ(a(), b());
  ASSERT_TRUE(ra[0].range && rb[0].range);
  EXPECT_GT(*ra[0].range, 2.0);
  EXPECT_LT(*rb[0].range, 1.0);
  int same = 0;
  for (std::size_t i = 1; i < ring.size(); ++i) {
    // Sensors whose physics the pillar leaves alone report exactly the same range.
    if (ra[i].kind != rb[i].kind || ra[i].target != rb[i].target || ra[i].true_range != rb[i].true_range) continue;
    ++same;
    EXPECT_EQ(ra[i].range, rb[i].range) << "sensor " << i;
  }
  EXPECT_GE(same, 18);
}

TEST(Simulator, ClutterOccludesAWallAndEchoes) {
  SimulatorConfig c = exact();
  c.clutter = {Target::cylinder(V(1.5, 0.0), 0.2)};  // a person between the sensor and the wall
  const Scene map = wall_scene();
  const Simulator sim(map, c);
  EXPECT_EQ(sim.map_targets(), 1);
  const SimulatedEcho e = one(sim, {0, 0, 0});
  ASSERT_TRUE(e.range);
  EXPECT_NEAR(*e.range, 1.3, 1e-12);
  EXPECT_TRUE(sim.is_clutter(e.target));
  // The person hides the wall even when silent; the map alone still answers at 3 m.
  c.cylinder.miss = 1.0;
  EXPECT_FALSE(one(Simulator(map, c), {0, 0, 0}).range);
  EXPECT_NEAR(*one(Simulator(map, exact()), {0, 0, 0}).range, 3.0, 1e-12);
}

TEST(Simulator, FurnitureBoxEchoesFromItsFacesAndHidesWhatIsBehind) {
  SimulatorConfig c = exact();
  c.clutter = furniture_box(V(1.5, 0.0), V(0.6, 1.0), 0.0);
  const Simulator sim(wall_scene(), c);
  const SimulatedEcho e = one(sim, {0, 0.1, 0});
  ASSERT_TRUE(e.range);
  EXPECT_NEAR(*e.range, 1.2, 1e-12);  // the face at x = 1.2
  EXPECT_TRUE(sim.is_clutter(e.target));
}

TEST(Simulator, ScatteredPeopleKeepTheirDistances) {
  const testing::TestScene ts = testing::l_room();
  const Scene scene = make_scene(ts.map);
  std::mt19937_64 rng(8);
  const std::vector<V> path{V(1, 1), V(3, 3)};
  const std::vector<Target> people = scatter_people(12, ts.free, rng, &scene, path);
  ASSERT_EQ(people.size(), 12u);
  for (std::size_t i = 0; i < people.size(); ++i) {
    EXPECT_EQ(people[i].type, TargetType::Cylinder);
    EXPECT_EQ(people[i].radius, 0.2);
    // At least 0.6 m from the segment (1, 1) - (3, 3), i.e. from the line y = x within it.
    const V q = people[i].a;
    const double u = std::clamp((q - path[0]).dot(V(1, 1)) / 4.0, 0.0, 1.0);
    EXPECT_GE((path[0] + u * V(2, 2) - q).norm(), 0.6 - 1e-9);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((people[i].a - people[j].a).norm(), 0.6);
    // The pillar at (2, 2.2), r = 0.25.
    EXPECT_GE((people[i].a - V(2.0, 2.2)).norm(), 0.25 + 0.2 + 0.3 - 1e-9);
  }
  std::mt19937_64 again(8);
  const auto same = scatter_people(12, ts.free, again, &scene, path);
  for (std::size_t i = 0; i < people.size(); ++i) EXPECT_EQ(people[i].a, same[i].a);
}

// Distance from o along the direction d to the first wall or cylinder (brute force).
double ray_distance(const Scene& scene, const V& o, const V& d) {
  double best = 1e9;
  for (const Target& t : scene.targets()) {
    if (t.type == TargetType::Plane) {
      const V e = t.b - t.a, w = t.a - o;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const double tt = (w.x() * e.y() - w.y() * e.x()) / den, u = (w.x() * d.y() - w.y() * d.x()) / den;
      if (u >= 0 && u <= 1 && tt > 0) best = std::min(best, tt);
    } else if (t.type == TargetType::Cylinder) {
      const V w = o - t.a;
      const double b = w.dot(d), disc = b * b - (w.squaredNorm() - t.radius * t.radius);
      if (disc >= 0 && -b - std::sqrt(disc) > 0) best = std::min(best, -b - std::sqrt(disc));
    }
  }
  return best;
}

double axis_distance(const Scene& scene, const Pose2& s) {
  return ray_distance(scene, s.translation(), V(std::cos(s.theta), std::sin(s.theta)));
}

TEST(Simulator, MultiBounceByTheMirrorImage) {
  // The sensor at (0, 1) looks down at 45 degrees onto the floor wall y = 0 (silent: outside
  // its cone). The pulse bounces at (1, 0) and meets the wall x + y = 5 square on at (3, 2).
  const Scene scene({Target::plane(V(-5, 0), V(5, 0)), Target::plane(V(4.5, 0.5), V(1.5, 3.5))});
  const Pose2 sensor{0, 1, -45 * kDeg};
  EXPECT_FALSE(one(Simulator(scene, exact()), sensor).range);  // nothing direct
  SimulatorConfig c = exact();
  c.multipath.probability = 1.0;
  const SimulatedEcho e = one(Simulator(scene, c), sensor);
  ASSERT_TRUE(e.range);
  EXPECT_EQ(e.kind, EchoKind::Multipath);
  EXPECT_EQ(e.mirror, 0);
  EXPECT_EQ(e.target, 1);
  EXPECT_NEAR(*e.range, std::sqrt(2.0) + 2.0 * std::sqrt(2.0), 1e-9);  // |s B| + |B P|
  EXPECT_NEAR((e.bounce - V(1, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((e.point - V(3, 2)).norm(), 0.0, 1e-9);
  EXPECT_GT(*e.range, axis_distance(scene, sensor) + 1.0);
  // A pillar on the second leg blocks it.
  const Scene blocked(
      {Target::plane(V(-5, 0), V(5, 0)), Target::plane(V(4.5, 0.5), V(1.5, 3.5)), Target::cylinder(V(2, 1), 0.1)});
  c.cylinder.miss = 1.0;
  EXPECT_FALSE(one(Simulator(blocked, c), sensor).range);
}

TEST(Simulator, MultiBounceRangesInARoomAreLongerThanTheNearestSurface) {
  const testing::TestScene ts = testing::l_room();
  const Scene scene = make_scene(ts.map);
  SimulatorConfig c = exact();
  c.multipath.probability = 1.0;
  const Simulator sim(scene, c), direct_only(scene, exact());
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(21);
  int bounces = 0, longer = 0, beyond_axis = 0;
  for (int k = 0; k < 200; ++k) {
    const Pose2 robot = testing::random_pose(ts, rng);
    std::mt19937_64 r1(k), r2(k);
    const auto m = sim.scan_detailed(ring, robot, r1), d = direct_only.scan_detailed(ring, robot, r2);
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (m[i].kind != EchoKind::Multipath) {
        EXPECT_EQ(m[i].range, d[i].range);  // otherwise unchanged
        continue;
      }
      ++bounces;
      // The echo left the sensor towards the bounce point: the nearest surface that way is the
      // mirror wall, and the range is longer than that.
      const V s = robot.compose(ring[i]).translation();
      const double nearest = ray_distance(scene, s, (m[i].bounce - s).normalized());
      EXPECT_NEAR(nearest, (m[i].bounce - s).norm(), 1e-6);
      longer += *m[i].range > nearest + 0.01;
      beyond_axis += *m[i].range > axis_distance(scene, robot.compose(ring[i]));
      if (d[i].range) {
        EXPECT_LT(*m[i].range, *d[i].range);  // only when it arrives first
      }
    }
  }
  EXPECT_GT(bounces, 100);
  EXPECT_EQ(longer, bounces);
  EXPECT_GT(beyond_axis, 0.9 * bounces);  // and almost always beyond the wall along the axis
}

TEST(Simulator, CrosstalkGivesOccasionalShortSpuriousRanges) {
  const testing::TestScene ts = testing::rectangle_room();
  const Scene scene = make_scene(ts.map);
  SimulatorConfig c = exact();
  c.crosstalk.probability = 0.05;
  const Simulator sim(scene, c), clean(scene, exact());
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(13);
  int total = 0, spurious = 0;
  for (int k = 0; k < 300; ++k) {
    const Pose2 robot = testing::random_pose(ts, rng);
    std::mt19937_64 r1(k), r2(k);
    const auto x = sim.scan_detailed(ring, robot, r1), y = clean.scan_detailed(ring, robot, r2);
    for (std::size_t i = 0; i < ring.size(); ++i) {
      ++total;
      if (x[i].kind != EchoKind::Crosstalk) continue;
      ++spurious;
      ASSERT_TRUE(x[i].range);
      EXPECT_NE(x[i].source_sensor, static_cast<int>(i));
      if (y[i].range) {
        EXPECT_LT(*x[i].range, *y[i].range);
      }
    }
  }
  // 5 % chosen; only those arriving before the sensor's own echo count.
  EXPECT_GT(spurious, 0);
  EXPECT_LT(spurious, 0.05 * total);
}

TEST(Simulator, RealisticConfigRunsAndRejectsNonsense) {
  const testing::TestScene ts = testing::gallery();
  const Scene scene = make_scene(ts.map);
  const Simulator sim(scene, SimulatorConfig::realistic());
  std::mt19937_64 rng(1);
  int heard = 0;
  for (int k = 0; k < 20; ++k)
    for (const auto& r : sim.scan(ring_pioneer(), testing::random_pose(ts, rng), rng)) heard += r.has_value();
  EXPECT_GT(heard, 20 * 16 / 4);
  SimulatorConfig bad;
  bad.dropout = 1.5;
  EXPECT_THROW(Simulator(scene, bad), ConfigError);
  bad = {};
  bad.range_sigma = -0.1;
  EXPECT_THROW(Simulator(scene, bad), ConfigError);
}

}  // namespace
}  // namespace echoloc
