// Step 1 of Algorithm 1: trial poses from two returns paired with two targets
// (generate_locations, Figs. 3-5 to 3-7) and the binary constraints that prune pairings.
#include "relocation/hypothesis.h"

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "data/observations.h"
#include "data/rings.h"
#include "geometry/scene.h"
#include "geometry/sonar_model.h"
#include "relocation/matching.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

V unit(double a) { return {std::cos(a), std::sin(a)}; }

enum class Kind { Plane, Corner, Cylinder };

const char* name(Kind k) {
  switch (k) {
    case Kind::Plane:
      return "plane";
    case Kind::Corner:
      return "corner";
    case Kind::Cylinder:
      return "cylinder";
  }
  return "?";
}

// A target of `kind` seen by the sensor at world pose `s` at range `range` along the bearing
// s.theta + `off` (the sensor axis points `off` away from the target's theta_t).
Target target_for(Kind kind, const Pose2& s, double range, double off) {
  const double bearing = s.theta + off;
  const V u = unit(bearing), p = s.translation();
  switch (kind) {
    case Kind::Plane: {
      // Perpendicular to the bearing, free side (left of a -> b) facing the sensor.
      const V foot = p + range * u, d(-u.y(), u.x());
      return Target::plane(foot - 3.0 * d, foot + 3.0 * d, FreeSide::Left);
    }
    case Kind::Corner:
      return Target::corner(p + range * u);
    case Kind::Cylinder:
      return Target::cylinder(p + (range + 0.3) * u, 0.3);
  }
  return {};
}

// The face of scene target k that the sensor at world position p hears.
Face face_of(const std::vector<Face>& faces, int k, const V& p) {
  for (const Face& f : faces)
    if (f.target == k && (!f.is_plane() || f.n.dot(p - f.p) > 0.0)) return f;
  ADD_FAILURE() << "no face for target " << k;
  return {};
}

bool near_truth(const TrialPose& t, const Pose2& truth, double xy = 0.01, double theta = 1.0 * kDeg) {
  return (t.position - truth.translation()).norm() <= xy && std::abs(wrap_angle(t.theta() - truth.theta)) <= theta;
}

// One pairing of sensors i and j of a B21 ring with targets placed in front of them.
struct Pairing {
  Pose2 truth;
  std::vector<Pose2> ring = ring_b21();
  int i, j;
  Target ti, tj;
  std::vector<Face> faces;
  std::vector<Echo> echoes;  // echoes[0] from sensor i, echoes[1] from sensor j
  Face fi, fj;

  Pairing(Kind ki, Kind kj, const Pose2& robot, int si, int sj, double ri, double rj, double off_i, double off_j)
      : truth(robot), i(si), j(sj) {
    const Pose2 wi = truth.compose(ring[i]), wj = truth.compose(ring[j]);
    ti = target_for(ki, wi, ri, off_i);
    tj = target_for(kj, wj, rj, off_j);
    const Scene scene({ti, tj});
    faces = make_faces(scene);
    // Exact ranges from the measurement model.
    const Prediction pi = target_geometry(wi.translation(), scene.targets()[0]);
    const Prediction pj = target_geometry(wj.translation(), scene.targets()[1]);
    EXPECT_TRUE(pi.visible() && pj.visible());
    const std::vector<Observation> obs{{ring[i], pi.range, 0, i, 0.0}, {ring[j], pj.range, 0, j, 0.0}};
    echoes = make_echoes(obs, 0.0, 10.0);
    fi = face_of(faces, 0, wi.translation());
    fj = face_of(faces, 1, wj.translation());
  }
};

std::string describe(int n, const TrialPose* out, const Pose2& truth) {
  std::string s = std::to_string(n) + " poses, truth (" + std::to_string(truth.x) + ", " + std::to_string(truth.y) +
                  ", " + std::to_string(truth.theta / kDeg) + ")";
  for (int k = 0; k < n; ++k)
    s += "; (" + std::to_string(out[k].position.x()) + ", " + std::to_string(out[k].position.y()) + ", " +
         std::to_string(out[k].theta() / kDeg) + ")";
  return s;
}

TEST(Echoes, MakeEchoesKeepsSensorOffsetsAndFiltersRanges) {
  const auto ring = ring_b21();
  ASSERT_EQ(ring.size(), 24u);
  for (const Pose2& s : ring) EXPECT_NEAR(s.translation().norm(), 0.26, 1e-12);  // off centre
  const std::vector<Observation> obs{
      {ring[3], 1.5, 0, 3, 0}, {ring[4], 0.05, 0, 4, 0}, {ring[5], 12.0, 0, 5, 0}, {ring[6], 2.0, 0, 6, 0}};
  const auto e = make_echoes(obs, 0.1, 10.0);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].observation, 0);
  EXPECT_EQ(e[1].observation, 3);
  EXPECT_EQ(e[0].s, ring[3].translation());
  EXPECT_DOUBLE_EQ(e[0].heading, ring[3].theta);
  EXPECT_DOUBLE_EQ(e[1].range, 2.0);
}

TEST(Faces, TwoPerTwoSidedPlaneOnePerOtherTarget) {
  const Scene scene({Target::plane(V(0, 0), V(2, 0)), Target::plane(V(0, 0), V(0, 2), FreeSide::Right),
                     Target::corner(V(1, 1)), Target::cylinder(V(3, 3), 0.5)});
  const auto faces = make_faces(scene);
  ASSERT_EQ(faces.size(), 5u);
  // The two faces of the x-axis wall: normals up and down, c = 0, alpha = bearing of -n.
  EXPECT_EQ(faces[0].target, 0);
  EXPECT_EQ(faces[1].target, 0);
  EXPECT_NEAR(faces[0].n.dot(faces[1].n), -1.0, 1e-12);
  for (int k : {0, 1}) {
    EXPECT_NEAR(std::abs(faces[k].n.y()), 1.0, 1e-12);
    EXPECT_NEAR(faces[k].c, 0.0, 1e-12);
    EXPECT_NEAR(wrap_angle(faces[k].alpha - std::atan2(-faces[k].n.y(), -faces[k].n.x())), 0.0, 1e-12);
  }
  // (0,0)->(0,2) free on the right: +x.
  EXPECT_EQ(faces[2].target, 1);
  EXPECT_NEAR(faces[2].n.x(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(wrap_angle(faces[2].alpha - kPi)), 0.0, 1e-12);
  EXPECT_EQ(faces[3].type, TargetType::Corner);
  EXPECT_EQ(faces[4].type, TargetType::Cylinder);
  EXPECT_DOUBLE_EQ(faces[4].radius, 0.5);
  EXPECT_DOUBLE_EQ(faces[3].radius, 0.0);
  EXPECT_NEAR(face_distance(faces[3], faces[4]), std::sqrt(8.0) - 0.5, 1e-12);
  EXPECT_NEAR(face_distance(faces[0], faces[3]), 1.0, 1e-12);
  EXPECT_NEAR(face_distance(faces[0], faces[2]), 0.0, 1e-12);
}

// ---------------------------------------------------------------- generate_locations

struct Case {
  Kind a, b;
};

// ctest and gtest print a Case as "plane-corner", not as its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << name(c.a) << "-" << name(c.b); }

class GenerateLocations : public ::testing::TestWithParam<Case> {};

// Sensors aimed straight at their targets: the trial pose is the truth.
TEST_P(GenerateLocations, RecoversTheTruthFromOffCentreSensors) {
  const Case c = GetParam();
  const RelocationConfig config;
  // Headings not aligned to the axes; sensors 30 and 105 degrees off the robot's heading.
  for (const Pose2& truth : {Pose2{3.2, 1.7, 0.37}, Pose2{-1.4, 2.9, -2.61}, Pose2{0.3, -4.1, 1.9}}) {
    for (bool swap : {false, true}) {
      const Pairing p =
          swap ? Pairing(c.b, c.a, truth, 7, 2, 1.6, 2.3, 0, 0) : Pairing(c.a, c.b, truth, 2, 7, 2.3, 1.6, 0, 0);
      ASSERT_EQ(p.echoes.size(), 2u);
      TrialPose out[2];
      const int n = generate_locations(p.echoes[0], p.fi, p.echoes[1], p.fj, config, out);
      ASSERT_GE(n, 1);
      ASSERT_LE(n, 2);
      EXPECT_TRUE(near_truth(out[0], truth) || (n == 2 && near_truth(out[1], truth)))
          << name(swap ? c.b : c.a) << "-" << name(swap ? c.a : c.b) << ": " << describe(n, out, truth);
      // The same ranges with the sensors taken at the robot centre miss the truth: the 0.26 m
      // mounting offset is part of the constraint.
      std::vector<Echo> centred = p.echoes;
      for (Echo& e : centred) e.s = V::Zero();
      TrialPose wrong[2];
      const int m = generate_locations(centred[0], p.fi, centred[1], p.fj, config, wrong);
      for (int k = 0; k < m; ++k) EXPECT_FALSE(near_truth(wrong[k], truth, 0.05, 90 * kDeg));
    }
  }
}

// Sensors pointing a few degrees either side of their targets: still within 1 cm and 1 deg.
TEST_P(GenerateLocations, RecoversTheTruthWithAxesNearTheTargets) {
  const Case c = GetParam();
  const RelocationConfig config;
  const Pose2 truth{2.1, -0.6, 0.83};
  const Pairing p(c.a, c.b, truth, 22, 3, 1.9, 2.6, 1.5 * kDeg, -1.5 * kDeg);
  TrialPose out[2];
  const int n = generate_locations(p.echoes[0], p.fi, p.echoes[1], p.fj, config, out);
  ASSERT_GE(n, 1);
  EXPECT_TRUE(near_truth(out[0], truth) || (n == 2 && near_truth(out[1], truth))) << describe(n, out, truth);
}

INSTANTIATE_TEST_SUITE_P(AllPairingTypes, GenerateLocations,
                         ::testing::Values(Case{Kind::Plane, Kind::Plane}, Case{Kind::Plane, Kind::Corner},
                                           Case{Kind::Plane, Kind::Cylinder}, Case{Kind::Corner, Kind::Corner},
                                           Case{Kind::Corner, Kind::Cylinder}, Case{Kind::Cylinder, Kind::Cylinder}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::string(name(i.param.a)) + "_" + name(i.param.b);
                         });

TEST(GenerateLocationsCount, PlanePlaneGivesOnePose) {
  const Pairing p(Kind::Plane, Kind::Plane, {1, 1, 0.2}, 0, 6, 2.0, 1.5, 0, 0);
  TrialPose out[2];
  EXPECT_EQ(generate_locations(p.echoes[0], p.fi, p.echoes[1], p.fj, RelocationConfig{}, out), 1);
}

TEST(GenerateLocationsCount, ParallelPlanesGiveNone) {
  const RelocationConfig config;
  // Sensors 0 and 12 face opposite ways: the walls in front and behind are parallel.
  const Pairing p(Kind::Plane, Kind::Plane, {1, 1, 0.2}, 0, 12, 2.0, 1.5, 0, 0);
  TrialPose out[2];
  EXPECT_EQ(generate_locations(p.echoes[0], p.fi, p.echoes[1], p.fj, config, out), 0);
  // Two returns on the same face: parallel constraint lines.
  EXPECT_EQ(generate_locations(p.echoes[0], p.fi, p.echoes[1], p.fi, config, out), 0);
}

// A line and a circle, or two circles, cross twice. The second crossing is a pose where the two
// sensors would look straight at their targets at headings far apart; with beta near 180 deg
// nothing rules it out, with the default beta it may be dropped, but never the truth.
TEST(GenerateLocationsCount, LineAndCircleOrTwoCirclesGiveUpToTwoPoses) {
  RelocationConfig wide;
  wide.beta = 170 * kDeg;
  const RelocationConfig config;
  const Pose2 truth{1, 1, 0.2};
  for (auto [a, b] : {std::pair{Kind::Plane, Kind::Corner}, std::pair{Kind::Corner, Kind::Corner},
                      std::pair{Kind::Cylinder, Kind::Corner}, std::pair{Kind::Plane, Kind::Cylinder},
                      std::pair{Kind::Cylinder, Kind::Cylinder}}) {
    const Pairing p(a, b, truth, 2, 7, 2.0, 1.5, 0, 0);
    TrialPose out[2];
    ASSERT_EQ(generate_locations(p.echoes[0], p.fi, p.echoes[1], p.fj, wide, out), 2) << name(a) << "-" << name(b);
    EXPECT_GT((out[0].position - out[1].position).norm(), 0.1);
    EXPECT_TRUE(near_truth(out[0], truth) || near_truth(out[1], truth)) << name(a) << "-" << name(b);
    const int n = generate_locations(p.echoes[0], p.fi, p.echoes[1], p.fj, config, out);
    ASSERT_GE(n, 1) << name(a) << "-" << name(b);
    EXPECT_TRUE(near_truth(out[0], truth) || (n == 2 && near_truth(out[1], truth))) << name(a) << "-" << name(b);
  }
}

TEST(GenerateLocationsCount, CirclesTooFarApartGiveNone) {
  const RelocationConfig config;
  const Pairing p(Kind::Corner, Kind::Corner, {1, 1, 0.2}, 2, 7, 2.0, 1.5, 0, 0);
  std::vector<Echo> e = p.echoes;
  Face far = p.fj;
  far.p += V(30, 0);  // 30 m away: the range circles cannot meet
  TrialPose out[2];
  EXPECT_EQ(generate_locations(e[0], p.fi, e[1], far, config, out), 0);
}

// ---------------------------------------------------------------- binary constraints

TEST(BinaryConstraints, AngleConstraintRejectsPlanesWhoseNormalsDisagree) {
  RelocationConfig config;
  const Pose2 truth{1.0, 2.0, 0.37};
  // Sensors 0 and 6 are 90 degrees apart; long walls in front of each.
  const Pairing p(Kind::Plane, Kind::Plane, truth, 0, 6, 2.0, 1.8, 0, 0);
  const Echo &e1 = p.echoes[0], &e2 = p.echoes[1];
  EXPECT_TRUE(binary_constraints(e1, p.fi, e2, p.fj, config));

  // e2 paired with a wall parallel to e1's: the implied headings differ by 90 degrees > beta.
  Face parallel = p.fi;
  parallel.target = 5;
  EXPECT_FALSE(binary_constraints(e1, p.fi, e2, parallel, config));

  // Rotating e2's wall about its foot by gamma changes its implied heading by gamma.
  const Pose2 w2 = truth.compose(p.ring[6]);
  for (double gamma : {0.9, -0.9, 1.1, -1.1}) {
    const V foot = w2.translation() + 1.8 * unit(w2.theta);
    const double g = gamma * config.beta;
    const V d = unit(w2.theta + 0.5 * kPi + g);
    const Scene scene({p.ti, Target::plane(foot - 10.0 * d, foot + 10.0 * d, FreeSide::Left)});
    const auto faces = make_faces(scene);
    ASSERT_EQ(faces.size(), 2u);
    const bool pass = binary_constraints(e1, faces[0], e2, faces[1], config);
    EXPECT_EQ(pass, std::abs(gamma) < 1.0) << "gamma " << gamma;
  }
  // The angle constraint is for plane pairs only: a corner with the same echo passes.
  const Pairing q(Kind::Plane, Kind::Corner, truth, 0, 6, 2.0, 1.8, 0, 0);
  EXPECT_TRUE(binary_constraints(q.echoes[0], q.fi, q.echoes[1], q.fj, config));
}

TEST(BinaryConstraints, VisibilityRegionsRejectTargetsTooFarApart) {
  const RelocationConfig config;
  const Pose2 truth{4.0, -3.0, -1.2};
  for (auto [a, b] : {std::pair{Kind::Corner, Kind::Corner}, std::pair{Kind::Plane, Kind::Corner},
                      std::pair{Kind::Cylinder, Kind::Plane}, std::pair{Kind::Plane, Kind::Plane}}) {
    const Pairing p(a, b, truth, 4, 9, 2.0, 2.0, 0, 0);
    EXPECT_TRUE(binary_constraints(p.echoes[0], p.fi, p.echoes[1], p.fj, config)) << name(a) << "-" << name(b);
    // The second target moved 20 m: with 2 m ranges no two sensors 0.26 m apart can be on
    // both loci.
    for (V shift : {V(20, 0), V(0, -20), V(-14.1, 14.1)}) {
      Face far = p.fj;
      far.p += shift;
      far.q += shift;
      far.c = far.n.dot(far.p);
      EXPECT_FALSE(binary_constraints(p.echoes[0], p.fi, p.echoes[1], far, config))
          << name(a) << "-" << name(b) << " shifted " << shift.transpose();
      EXPECT_FALSE(binary_constraints(p.echoes[1], far, p.echoes[0], p.fi, config));
    }
  }
}

// The binary distance constraint of point pairs is exact with respect to step 2: every
// pairing of two points that Matcher::feasible accepts at some pose passes it, and it rejects
// most of the rest. Targets are placed where step 2 accepts them (ranges within r_e, bearing
// offsets from the axes differing by at most beta, any heading), then moved along their line.
TEST(BinaryConstraints, PointDistanceConstraintKeepsEveryPairingStepTwoAccepts) {
  const RelocationConfig config;
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(47);
  std::uniform_int_distribution<int> sensor(0, static_cast<int>(ring.size()) - 1);
  std::uniform_real_distribution<double> range(0.3, 8.0), turn(-kPi, kPi), within(-1.0, 1.0), radius(0.05, 0.4);
  int feasible = 0, rejected = 0, far_tried = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int i = sensor(rng), j = sensor(rng);
    if (i == j) continue;
    const bool cylinders = trial % 4 == 0;
    const double ri = cylinders ? radius(rng) : 0.0, rj = cylinders ? radius(rng) : 0.0;
    const double o1 = turn(rng), o2 = o1 + within(rng) * config.beta;  // offsets from the axes
    const std::vector<Observation> obs{{ring[i], range(rng), 0, i, 0}, {ring[j], range(rng), 0, j, 0}};
    const auto e = make_echoes(obs, 0, 10);
    const EchoPair pair(e[0], e[1], config);
    // The robot at the origin, heading 0: targets in the robot frame.
    const auto place = [&](const Echo& echo, double off, double r) {
      return V(echo.s + (echo.range + r + within(rng) * 0.99 * config.range_tolerance) * unit(echo.heading + off));
    };
    const V p1 = place(e[0], o1, ri), p2 = place(e[1], o2, rj);
    const auto target = [](const V& p, double r) { return r > 0.0 ? Target::cylinder(p, r) : Target::corner(p); };
    const Scene scene({target(p1, ri), target(p2, rj)});
    const std::vector<Face> faces = make_faces(scene);
    const Matcher matcher(scene, config);
    HeadingInterval h;
    std::vector<Match> matches;
    if (matcher.feasible(PlacedPose(Pose2{0, 0, 0}), e[0], 0, e[1], 1, h, matches)) {
      ++feasible;
      ASSERT_TRUE(binary_constraints(pair, faces[0], faces[1], config))
          << "sensors " << i << ", " << j << " offsets " << o1 << ", " << o2;
    }
    // The second target moved along the line between them, past the interval's ends.
    for (double beyond : {pair.point_hi + rj + ri + 0.05, std::max(0.0, pair.point_lo - ri - rj - 0.05)}) {
      if (beyond >= pair.point_lo - ri - rj && beyond <= pair.point_hi + ri + rj) continue;
      Face moved = faces[1];
      moved.p = p1 + beyond * (p2 - p1).normalized();
      ++far_tried;
      rejected += !binary_constraints(pair, faces[0], moved, config);
    }
  }
  EXPECT_GT(feasible, 1500);
  EXPECT_EQ(rejected, far_tried);
  EXPECT_GT(far_tried, 4000);
}

// The same for a point and a wall: every pairing step 2 accepts passes, whichever return
// heard the wall; and the point moved off the interval along the wall's normal fails.
TEST(BinaryConstraints, PointInFrontOfWallConstraintKeepsEveryPairingStepTwoAccepts) {
  const RelocationConfig config;
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(53);
  std::uniform_int_distribution<int> sensor(0, static_cast<int>(ring.size()) - 1);
  std::uniform_real_distribution<double> range(0.3, 8.0), turn(-kPi, kPi), within(-1.0, 1.0);
  int feasible = 0, rejected = 0, far_tried = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int i = sensor(rng), j = sensor(rng);
    if (i == j) continue;
    const double radius = trial % 3 == 0 ? 0.2 : 0.0;
    const std::vector<Observation> obs{{ring[i], range(rng), 0, i, 0}, {ring[j], range(rng), 0, j, 0}};
    const auto e = make_echoes(obs, 0, 10);
    const bool wall_first = trial % 2 == 0;  // which return heard the wall
    const Echo& point_echo = wall_first ? e[1] : e[0];
    const Echo& wall_echo = wall_first ? e[0] : e[1];
    const double o_wall = turn(rng), o_point = o_wall + within(rng) * config.beta;
    const auto noisy = [&](double r) { return r + within(rng) * 0.99 * config.range_tolerance; };
    const V m = unit(wall_echo.heading + o_wall);  // from the sensor to the wall
    const V foot = wall_echo.s + noisy(wall_echo.range) * m, along(-m.y(), m.x());
    const V p = point_echo.s + (noisy(point_echo.range) + radius) * unit(point_echo.heading + o_point);
    const Target point = radius > 0.0 ? Target::cylinder(p, radius) : Target::corner(p);
    const Target wall = Target::plane(foot - 20.0 * along, foot + 20.0 * along, FreeSide::Left);  // faces the sensor
    const Scene scene(wall_first ? std::vector<Target>{wall, point} : std::vector<Target>{point, wall});
    const std::vector<Face> faces = make_faces(scene);
    ASSERT_EQ(faces.size(), 2u);
    const EchoPair pair(e[0], e[1], config);
    const Matcher matcher(scene, config);
    HeadingInterval h;
    std::vector<Match> matches;
    const int k = wall_first ? 1 : 0;  // EchoPair's index: [0] when e1 heard the point
    if (matcher.feasible(PlacedPose(Pose2{0, 0, 0}), e[0], 0, e[1], 1, h, matches)) {
      ++feasible;
      ASSERT_TRUE(binary_constraints(pair, faces[0], faces[1], config)) << "sensors " << i << ", " << j;
    }
    const Face& wall_face = faces[wall_first ? 0 : 1];
    for (double beyond : {pair.wall_hi[k] + radius + 0.05, pair.wall_lo[k] - radius - 0.05}) {
      std::vector<Face> moved = faces;
      Face& pf = moved[wall_first ? 1 : 0];
      pf.p += (beyond - (wall_face.n.dot(pf.p) - wall_face.c)) * wall_face.n;
      ++far_tried;
      rejected += !binary_constraints(pair, moved[0], moved[1], config);
    }
  }
  EXPECT_GT(feasible, 1000);
  EXPECT_EQ(rejected, far_tried);
}

// How much the constraint prunes: two sensors looking opposite ways, 4 m returns each. The
// loci alone allow any distance up to 8.5 m; the cones only 6.4 - 8.7 m (the distance is about
// R1 + R2 when the targets lie along the axes, 2 x 4 cos 25 deg when they lie beta apart).
TEST(BinaryConstraints, OppositeSensorsHearPointsFarApart) {
  const RelocationConfig config;
  const std::vector<Pose2> ring = ring_b21();
  const int half = static_cast<int>(ring.size()) / 2;
  const std::vector<Observation> obs{{ring[0], 4.0, 0, 0, 0}, {ring[half], 4.0, 0, half, 0}};
  const auto e = make_echoes(obs, 0, 10);
  ASSERT_NEAR(std::abs(wrap_angle(e[0].heading - e[1].heading)), kPi, 1e-9);
  const EchoPair pair(e[0], e[1], config);
  EXPECT_GT(pair.point_lo, 6.0);
  EXPECT_LT(pair.point_hi, 9.0);
  const auto at = [](double d) {
    const Scene scene({Target::corner(V(0, 0)), Target::corner(V(d, 0))});
    return make_faces(scene);
  };
  EXPECT_FALSE(binary_constraints(pair, at(3.0)[0], at(3.0)[1], config));
  EXPECT_TRUE(binary_constraints(pair, at(8.0)[0], at(8.0)[1], config));
}

TEST(BinaryConstraints, DistanceSlackIsTheSensorSpacingPlusTwiceRangeTolerance) {
  RelocationConfig config;
  config.range_tolerance = 0.05;
  // Two corners; sensors 0 and 12 are 0.52 m apart. Loci: circles of radius 1 around each.
  const std::vector<Pose2> ring = ring_b21();
  const std::vector<Observation> obs{{ring[0], 1.0, 0, 0, 0}, {ring[12], 1.0, 0, 12, 0}};
  const auto e = make_echoes(obs, 0, 10);
  const double spacing = (e[0].s - e[1].s).norm();
  ASSERT_NEAR(spacing, 0.52, 1e-12);
  for (double gap : {0.0, 0.3, spacing + 0.09, spacing + 0.11, 2.0}) {
    const Scene scene({Target::corner(V(0, 0)), Target::corner(V(2.0 + gap, 0))});
    const auto faces = make_faces(scene);
    EXPECT_EQ(binary_constraints(e[0], faces[0], e[1], faces[1], config), gap <= spacing + 0.1) << gap;
  }
}

}  // namespace
}  // namespace echoloc

namespace echoloc {
namespace {

// The unary constraint: in a 3 m wide corridor a wall is seen from at most 3 m (the opposite
// wall blocks every perpendicular), except through a doorway in that wall.
TEST(FaceClearance, CorridorWidthAndADoorway) {
  const V a(0, 0), b(20, 0), c(20, 3), d(0, 3);
  const Scene closed({Target::plane(a, b, FreeSide::Left), Target::plane(c, d, FreeSide::Left)});
  const Scene door({Target::plane(a, b, FreeSide::Left), Target::plane(c, V(12, 3), FreeSide::Left),
                    Target::plane(V(11, 3), d, FreeSide::Left)});
  const auto floor_face = [](const Scene& s) {
    for (const Face& f : make_faces(s))
      if (f.target == 0) return f;
    return Face{};
  };
  EXPECT_NEAR(face_clearance(closed, floor_face(closed), 10.0), 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(face_clearance(door, floor_face(door), 10.0), 10.0);  // through the 1 m doorway
  // Points, corners and cylinders are not bounded.
  const Scene pillar({Target::cylinder(V(0, 0), 0.2), Target::plane(V(-5, 1), V(5, 1))});
  for (const Face& f : make_faces(pillar)) {
    if (!f.is_plane()) {
      EXPECT_DOUBLE_EQ(face_clearance(pillar, f, 7.0), 7.0);
    }
  }
}

// Soundness against the sonar model's own occlusion test: for random walls, any sensor that
// sees a face along its perpendicular (unoccluded, on the face's side) is within its clearance.
TEST(FaceClearance, NeverBelowAnUnoccludedPerpendicular) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> coord(0, 20), len(0.5, 8), ang(-kPi, kPi), unit01(0, 1), range(0.05, 10);
  int seen = 0, bounded = 0;
  for (int scene_k = 0; scene_k < 20; ++scene_k) {
    std::vector<Target> walls;
    for (int k = 0; k < 40; ++k) {
      const V p(coord(rng), coord(rng));
      // Mostly axis-aligned, as in buildings, some at any angle.
      const double t = k % 3 ? std::round(ang(rng) / (kPi / 2)) * (kPi / 2) : ang(rng);
      walls.push_back(Target::plane(p, p + len(rng) * unit(t)));
    }
    const Scene scene(walls);
    for (const Face& f : make_faces(scene)) {
      const double clearance = face_clearance(scene, f, 10.0);
      bounded += clearance < 10.0;
      for (int k = 0; k < 30; ++k) {
        const V foot = f.p + unit01(rng) * (f.q - f.p);
        const V sensor = foot + range(rng) * f.n;
        if (scene.occluded(sensor, foot, f.target)) continue;
        ++seen;
        ASSERT_LE((sensor - foot).norm(), clearance + 1e-9) << "scene " << scene_k << " face of target " << f.target;
      }
    }
  }
  EXPECT_GT(seen, 1000);    // many perpendiculars were clear
  EXPECT_GT(bounded, 200);  // and many faces were bounded below the limit
}

}  // namespace
}  // namespace echoloc
