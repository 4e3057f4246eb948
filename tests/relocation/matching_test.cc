// Steps 2, 3 and 5 of Algorithm 1: matching predicted returns to the remaining echoes
// (Eq. 3.3), clustering and ranking, and the N / Delta pruning of the solution set (seen
// through Relocator).
#include "relocation/matching.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "data/observations.h"
#include "data/rings.h"
#include "data/simulator.h"
#include "relocation/cluster.h"
#include "relocation/relocate.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

std::vector<Observation> scan_observations(const std::vector<Pose2>& ring,
                                           const std::vector<std::optional<double>>& ranges) {
  std::vector<Observation> obs;
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ranges[i]) obs.push_back({ring[i], *ranges[i], 0, static_cast<int>(i), 0.0});
  return obs;
}

// The target each sensor of `obs` really heard: the nearest visible one under the simulator's model.
std::vector<int> true_targets(const Scene& scene, const std::vector<Observation>& obs, const Pose2& robot,
                              const SonarModel& model) {
  std::vector<int> out;
  for (const Observation& o : obs) {
    int best = -1;
    double range = 1e9;
    for (int t = 0; t < static_cast<int>(scene.targets().size()); ++t) {
      const Prediction p = scene.predict(robot.compose(o.sensor), t, model);
      if (p.visible() && p.range < range) range = p.range, best = t;
    }
    out.push_back(best);
  }
  return out;
}

const Echo& echo_for(const std::vector<Echo>& echoes, int observation) {
  return *std::find_if(echoes.begin(), echoes.end(), [&](const Echo& e) { return e.observation == observation; });
}

// ---------------------------------------------------------------- match_remaining

TEST(MatchRemaining, AtTheTruePoseEachEchoMatchesOnceWithinRangeTolerance) {
  const testing::TestScene ts = testing::l_room();
  const Scene scene = make_scene(ts.map);
  const SimulatorConfig sim;
  RelocationConfig config;
  config.sensor = sim.sensor_model();  // the matcher's model is the simulated sonar's
  const Matcher matcher(scene, config);
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(31);
  int matched = 0, echoes_total = 0, right_target = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Pose2 truth = testing::random_pose(ts, rng);
    const auto obs = scan_observations(ring, simulate_scan(scene, ring, truth, sim, rng));
    const auto echoes = make_echoes(obs, config.min_range, config.max_range);
    const auto truth_targets = true_targets(scene, obs, truth, sim.model);
    // The trial heading is known to a few degrees, as after step 2.
    HeadingInterval h{-3 * kDeg, 3 * kDeg};
    std::vector<Match> matches;
    ASSERT_TRUE(matcher.match_remaining(truth, echoes, h, matches, 0));
    std::set<int> seen;
    for (const Match& m : matches) {
      EXPECT_TRUE(seen.insert(m.observation).second) << "observation " << m.observation << " matched twice";
      const Echo& e = echo_for(echoes, m.observation);
      const Prediction p = target_geometry(truth.transform(e.s), scene.targets()[m.target]);
      ASSERT_TRUE(p.visible());
      EXPECT_LE(std::abs(p.range - e.range), e.gate);  // Eq. 3.3
      EXPECT_NEAR(m.residual, e.range - p.range, 1e-9);
      EXPECT_TRUE(in_cone(truth.theta + e.heading, p.theta_t,
                          config.sensor.cone(scene.targets()[m.target].type) + 6 * kDeg));  // Eq. 3.2 over h
      EXPECT_FALSE(scene.occluded(truth.transform(e.s), p.point, m.target));
      right_target += m.target == truth_targets[m.observation];
    }
    // Every heading left in h is consistent with every match; the truth (offset 0) still is.
    EXPECT_FALSE(h.empty());
    EXPECT_LE(h.lo, 0.0);
    EXPECT_GE(h.hi, 0.0);
    matched += static_cast<int>(matches.size());
    echoes_total += static_cast<int>(echoes.size());
  }
  EXPECT_GE(matched, 0.9 * echoes_total);
  EXPECT_GE(right_target, 0.95 * matched);
}

// Two free-standing corners either side of the sensor axis, both within r_e of the measured
// range: the closer prediction is matched, whichever comes first in the scene.
TEST(MatchRemaining, ClosestPredictionWins) {
  const RelocationConfig config;  // r_e = 0.10
  const Pose2 robot{1.0, 1.0, 0.3};
  const Pose2 mount{0.26, 0.0, 0.0};
  const Pose2 w = robot.compose(mount);
  auto at = [&](double range, double off) {
    return Target::corner(w.translation() + range * V(std::cos(w.theta + off), std::sin(w.theta + off)));
  };
  const std::vector<Observation> obs{{mount, 2.05, 0, 0, 0.0}};
  const auto echoes = make_echoes(obs, 0.0, 10.0);
  for (bool far_first : {false, true}) {
    const Target near = at(2.00, 10 * kDeg), far = at(2.07, -10 * kDeg);
    const Scene scene(far_first ? std::vector<Target>{far, near} : std::vector<Target>{near, far});
    const Matcher matcher(scene, config);
    HeadingInterval h{-0.3, 0.3};
    std::vector<Match> matches;
    ASSERT_TRUE(matcher.match_remaining(robot, echoes, h, matches, 1));
    ASSERT_EQ(matches.size(), 1u);
    EXPECT_EQ(matches[0].target, far_first ? 0 : 1);  // |2.07 - 2.05| < |2.00 - 2.05|
    EXPECT_NEAR(matches[0].residual, -0.02, 1e-9);
    // The heading interval is narrowed by the matched corner's cone: offset -10 deg +- 20 deg.
    EXPECT_NEAR(h.lo, -0.3, 1e-9);
    EXPECT_NEAR(h.hi, -10 * kDeg + config.sensor.half_cone(TargetType::Corner), 1e-9);
  }
  // Beyond r_e from both: no match, and `needed` cannot be met.
  const Scene scene({at(2.00, 0.1), at(2.3, -0.1)});
  const Matcher matcher(scene, config);
  const std::vector<Observation> mid{{mount, 2.15 + 0.011, 0, 0, 0.0}};
  HeadingInterval h{-0.1, 0.1};
  std::vector<Match> matches;
  EXPECT_FALSE(matcher.match_remaining(robot, make_echoes(mid, 0.0, 10.0), h, matches, 1));
  EXPECT_TRUE(matches.empty());
}

TEST(MatchRemaining, CandidatesOutsideTheHeadingIntervalAreNotMatched) {
  RelocationConfig config;
  config.sensor = SensorModel::single(50 * kDeg);  // the thesis's cone
  const Pose2 robot{0.0, 0.0, 0.0};
  const Pose2 mount{0.26, 0.0, 0.0};
  // A corner 40 degrees off the sensor axis at the right range.
  const V c = V(0.26, 0) + 2.0 * V(std::cos(40 * kDeg), std::sin(40 * kDeg));
  const Scene scene({Target::corner(c)});
  const Matcher matcher(scene, config);
  const auto echoes = make_echoes(std::vector<Observation>{{mount, 2.0, 0, 0, 0.0}}, 0.0, 10.0);
  {
    HeadingInterval h{-5 * kDeg, 5 * kDeg};  // the cone reaches 25 + 5 = 30 degrees only
    std::vector<Match> matches;
    matcher.match_remaining(robot, echoes, h, matches, 0);
    EXPECT_TRUE(matches.empty());
  }
  {
    HeadingInterval h{10 * kDeg, 20 * kDeg};  // a robot turned left brings it into the cone
    std::vector<Match> matches;
    matcher.match_remaining(robot, echoes, h, matches, 0);
    ASSERT_EQ(matches.size(), 1u);
    EXPECT_NEAR(h.lo, 15 * kDeg, 1e-9);
    EXPECT_NEAR(h.hi, 20 * kDeg, 1e-9);
  }
}

TEST(MatchRemaining, SkipsEchoesAlreadyMatchedAndStopsWhenNeededIsOutOfReach) {
  const testing::TestScene ts = testing::rectangle_room();
  const Scene scene = make_scene(ts.map);
  const RelocationConfig config;
  const Matcher matcher(scene, config);
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(8);
  const Pose2 truth = testing::random_pose(ts, rng);
  const auto obs = scan_observations(ring, simulate_scan(scene, ring, truth, SimulatorConfig{}, rng));
  const auto echoes = make_echoes(obs, 0.0, 10.0);
  ASSERT_GE(echoes.size(), 10u);
  // Observation 0 is already explained (by a made-up target): it is not matched again.
  HeadingInterval h{-0.05, 0.05};
  std::vector<Match> matches{{echoes[0].observation, 2, 0.0}};
  ASSERT_TRUE(matcher.match_remaining(truth, echoes, h, matches, 0));
  EXPECT_EQ(std::count_if(matches.begin(), matches.end(),
                          [&](const Match& m) { return m.observation == echoes[0].observation; }),
            1);
  EXPECT_GT(matches.size(), 5u);
  // More matches needed than echoes: false.
  HeadingInterval h2{-0.05, 0.05};
  std::vector<Match> none;
  EXPECT_FALSE(matcher.match_remaining(truth, echoes, h2, none, static_cast<int>(echoes.size()) + 1));
}

TEST(MatchRemaining, UniqueFeaturesMatchesEachTargetAtMostOnce) {
  const testing::TestScene ts = testing::l_room();
  const Scene scene = make_scene(ts.map);
  RelocationConfig shared, unique;
  unique.unique_features = true;
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(77);
  int repeats_shared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 truth = testing::random_pose(ts, rng);
    const auto obs = scan_observations(ring, simulate_scan(scene, ring, truth, SimulatorConfig{}, rng));
    const auto echoes = make_echoes(obs, 0.0, 10.0);
    for (const RelocationConfig* c : {&shared, &unique}) {
      const Matcher matcher(scene, *c);
      HeadingInterval h{-0.05, 0.05};
      std::vector<Match> matches;
      matcher.match_remaining(truth, echoes, h, matches, 0);
      std::map<int, int> uses;
      for (const Match& m : matches) ++uses[m.target];
      int repeats = 0;
      for (auto [t, n] : uses) repeats += n - 1;
      if (c == &unique)
        EXPECT_EQ(repeats, 0) << "trial " << trial;
      else
        repeats_shared += repeats;
    }
  }
  // Without the option adjacent sonars share walls, so the option is what made the difference.
  EXPECT_GT(repeats_shared, 20);
}

// Step 2 for the two generating pairings. The robot faces -y at (5, 2.26): its forward sensor
// is 2 m above wall A (y = 0), its left sensor (facing +x) 4.74 m from wall B (x = 10).
TEST(Matcher, FeasibleChecksRangeConeAndOcclusionOfBothPairings) {
  RelocationConfig config;
  config.sensor = SensorModel::single(50 * kDeg);  // the thesis's cone: 40 deg off a wall is still heard
  const Target a = Target::plane(V(0, 0), V(10, 0), FreeSide::Left),
               b = Target::plane(V(10, 0), V(10, 10), FreeSide::Left);
  const Pose2 robot{5.0, 2.26, -0.5 * kPi};
  const Pose2 front{0.26, 0.0, 0.0}, left{0.0, 0.26, 0.5 * kPi};
  const Pose2 left_turned{0.0, 0.26, 0.5 * kPi + 40 * kDeg};  // same place, axis 40 deg off wall B's normal
  const std::vector<Observation> obs{
      {front, 2.0, 0, 0, 0.0}, {left, 4.74, 0, 1, 0.0}, {left, 4.95, 0, 2, 0.0}, {left_turned, 4.74, 0, 3, 0.0}};
  const auto e = make_echoes(obs, 0.0, 10.0);
  ASSERT_EQ(e.size(), 4u);
  const Scene scene({a, b});
  const Matcher matcher(scene, config);
  const double half = config.sensor.half_cone(TargetType::Plane);
  {
    HeadingInterval h;
    std::vector<Match> m;
    ASSERT_TRUE(matcher.feasible(PlacedPose(robot), e[0], 0, e[1], 1, h, m));
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[0].target, 0);
    EXPECT_EQ(m[1].target, 1);
    EXPECT_NEAR(m[1].residual, 0.0, 1e-9);
    EXPECT_NEAR(h.lo, -half, 1e-9);
    EXPECT_NEAR(h.hi, half, 1e-9);
  }
  {  // the second range is 0.21 m off: more than r_e
    HeadingInterval h;
    std::vector<Match> m;
    EXPECT_FALSE(matcher.feasible(PlacedPose(robot), e[0], 0, e[2], 1, h, m));
    EXPECT_TRUE(m.empty());
  }
  {  // the pairings swapped: each wall is at the wrong range for the other sensor
    HeadingInterval h;
    std::vector<Match> m;
    EXPECT_FALSE(matcher.feasible(PlacedPose(robot), e[0], 1, e[1], 0, h, m));
  }
  {  // a sensor 40 deg off its wall: the cones still share headings [-25, -15] deg ...
    HeadingInterval h;
    std::vector<Match> m;
    ASSERT_TRUE(matcher.feasible(PlacedPose(robot), e[0], 0, e[3], 1, h, m));
    EXPECT_NEAR(h.lo, -half, 1e-9);
    EXPECT_NEAR(h.hi, -40 * kDeg + half, 1e-9);
    // ... but none near the trial heading.
    HeadingInterval narrow{-0.01, 0.01};
    std::vector<Match> n;
    EXPECT_FALSE(matcher.feasible(PlacedPose(robot), e[0], 0, e[3], 1, narrow, n));
    EXPECT_TRUE(n.empty());
  }
  {  // from behind one-sided wall A
    HeadingInterval h;
    std::vector<Match> m;
    EXPECT_FALSE(matcher.feasible(PlacedPose({5.0, -2.26, 0.5 * kPi}), e[0], 0, e[1], 1, h, m));
  }
  {  // a pillar between the forward sensor and wall A
    const Scene blocked({a, b, Target::cylinder(V(5.0, 1.0), 0.3)});
    const Matcher m2(blocked, config);
    HeadingInterval h;
    std::vector<Match> m;
    EXPECT_FALSE(m2.feasible(PlacedPose(robot), e[0], 0, e[1], 1, h, m));
    EXPECT_TRUE(m.empty());
  }
}

// ---------------------------------------------------------------- cluster_and_rank

Solution solution(double x, double y, double theta_deg, int matches, double rms) {
  Solution s;
  s.pose = {x, y, theta_deg * kDeg};
  s.matches = matches;
  s.rms = rms;
  return s;
}

TEST(ClusterAndRank, MergesWithinTolerancesAndKeepsSeparatedApart) {
  RelocationConfig config;  // x_e = y_e = 0.10, theta_e = 10 deg
  const std::vector<Solution> in{
      solution(1.00, 1.00, 0, 8, 0.02),   // A
      solution(1.06, 0.96, 4, 8, 0.03),   // joins A
      solution(1.03, 1.02, -2, 7, 0.01),  // joins A, fewer matches: does not move the mean
      solution(3.00, 1.00, 0, 8, 0.01),   // B: far in x
      solution(1.00, 1.15, 0, 8, 0.04),   // C: 15 cm in y
      solution(1.00, 1.00, 90, 9, 0.05),  // D: same place, turned
      solution(1.02, 1.0, 12, 6, 0.01),   // E: 12 deg from A
  };
  const std::vector<Solution> out = cluster_and_rank(in, config);
  ASSERT_EQ(out.size(), 5u);
  // Ranked by matches, then rms.
  EXPECT_EQ(out[0].matches, 9);
  EXPECT_NEAR(out[0].pose.theta, 90 * kDeg, 1e-12);
  EXPECT_NEAR(out[1].pose.x, 3.0, 1e-12);  // B: 8 matches, rms 0.01
  // A: the mean of its 8-match members, the best member's numbers, three members.
  EXPECT_NEAR(out[2].pose.x, 1.03, 1e-12);
  EXPECT_NEAR(out[2].pose.y, 0.98, 1e-12);
  EXPECT_NEAR(out[2].pose.theta, 2 * kDeg, 1e-9);
  EXPECT_EQ(out[2].matches, 8);
  EXPECT_DOUBLE_EQ(out[2].rms, 0.02);
  EXPECT_EQ(out[2].cluster_size, 3);
  EXPECT_NEAR(out[3].pose.y, 1.15, 1e-12);  // C
  EXPECT_EQ(out[4].matches, 6);             // E
  for (std::size_t k = 1; k < out.size(); ++k) EXPECT_FALSE(better(out[k], out[k - 1]));
  int members = 0;
  for (const Solution& s : out) members += s.cluster_size;
  EXPECT_EQ(members, static_cast<int>(in.size()));
}

TEST(ClusterAndRank, HeadingsClusterAcrossThePiSeam) {
  const RelocationConfig config;
  const auto out = cluster_and_rank({solution(2, 2, 178, 7, 0.01), solution(2, 2, -176, 7, 0.02)}, config);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(std::abs(wrap_angle(out[0].pose.theta - 181 * kDeg)), 0.0, 1e-9);
  EXPECT_EQ(out[0].cluster_size, 2);
}

TEST(ClusterAndRank, RanksByMatchesThenRms) {
  const RelocationConfig config;
  const auto out = cluster_and_rank({solution(0, 0, 0, 6, 0.001), solution(5, 0, 0, 8, 0.05),
                                     solution(10, 0, 0, 8, 0.02), solution(15, 0, 0, 7, 0.0)},
                                    config);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_DOUBLE_EQ(out[0].pose.x, 10);
  EXPECT_DOUBLE_EQ(out[1].pose.x, 5);
  EXPECT_DOUBLE_EQ(out[2].pose.x, 15);
  EXPECT_DOUBLE_EQ(out[3].pose.x, 0);
  EXPECT_TRUE(better(out[0], out[1]));
  EXPECT_TRUE(better(out[1], out[2]));
}

TEST(ClusterAndRank, MaxSolutionsKeepsTheBest) {
  RelocationConfig config;
  config.max_solutions = 2;
  const auto out =
      cluster_and_rank({solution(0, 0, 0, 6, 0.0), solution(5, 0, 0, 8, 0.0), solution(10, 0, 0, 7, 0.0)}, config);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].matches, 8);
  EXPECT_EQ(out[1].matches, 7);
  EXPECT_TRUE(cluster_and_rank({}, config).empty());
}

// ---------------------------------------------------------------- N / Delta, through Relocator

bool has_pose(const RelocationResult& r, const Pose2& p) {
  return std::any_of(r.solutions.begin(), r.solutions.end(), [&](const Solution& s) {
    return std::hypot(s.pose.x - p.x, s.pose.y - p.y) < 0.1 && std::abs(wrap_angle(s.pose.theta - p.theta)) < 5 * kDeg;
  });
}

// The pose a w x h rectangle cannot tell from `p`: turned 180 degrees about the centre.
Pose2 twin(const Pose2& p, double w, double h) { return {w - p.x, h - p.y, wrap_angle(p.theta + kPi)}; }

struct DeltaRun {
  RelocationResult strict, loose;  // Delta = 0 and Delta = 2
};

DeltaRun relocate_both(const Scene& scene, const std::vector<Observation>& obs) {
  RelocationConfig strict, loose;
  strict.delta = 0;
  loose.delta = 2;
  return {Relocator(scene, strict).relocate(obs), Relocator(scene, loose).relocate(obs)};
}

// What holds for any scene: Delta = 0 keeps only solutions with the best match count, Delta = 2
// those within 2 of it, and widening never loses a solution.
void expect_delta_semantics(const DeltaRun& d, int trial) {
  ASSERT_FALSE(d.strict.solutions.empty()) << "trial " << trial;
  ASSERT_FALSE(d.loose.solutions.empty()) << "trial " << trial;
  EXPECT_GE(d.loose.solutions.size(), d.strict.solutions.size()) << "trial " << trial;
  EXPECT_EQ(d.strict.solutions[0].matches, d.loose.solutions[0].matches) << "trial " << trial;
  for (const Solution& s : d.strict.solutions) EXPECT_EQ(s.matches, d.strict.solutions[0].matches) << "trial " << trial;
  for (const Solution& s : d.loose.solutions)
    EXPECT_GE(s.matches, d.loose.solutions[0].matches - 2) << "trial " << trial;
  for (const Solution& s : d.strict.solutions) EXPECT_TRUE(has_pose(d.loose, s.pose)) << "trial " << trial;
}

TEST(SolutionSet, DeltaInASymmetricRectangle) {
  const double w = 5.0, h = 3.5;
  const testing::TestScene ts = testing::rectangle_room(w, h);
  const Scene scene = make_scene(ts.map);
  const std::vector<Pose2> ring = ring_b21();
  SimulatorConfig sim;
  sim.dropout = 0.1;
  std::mt19937_64 rng(2718);
  for (int trial = 0; trial < 8; ++trial) {
    const Pose2 truth = testing::random_pose(ts, rng);
    const auto obs = scan_observations(ring, simulate_scan(scene, ring, truth, sim, rng));
    const DeltaRun d = relocate_both(scene, obs);
    expect_delta_semantics(d, trial);
    // The truth and its twin explain the scan equally well: both are kept either way.
    for (const RelocationResult* r : {&d.strict, &d.loose}) {
      EXPECT_TRUE(has_pose(*r, truth)) << "trial " << trial;
      EXPECT_TRUE(has_pose(*r, twin(truth, w, h))) << "trial " << trial;
    }
  }
}

// Pruning by the map's free ground (geometry/ground.h): the same rectangle, but the map's free
// space is only its left half (as a SLAM grid that saw the right half as furniture or never saw
// it). The twin stands on the right, more than the ground margin away: it is no longer a place
// the robot can be, and the truth is the only answer; without the ground both are kept.
TEST(SolutionSet, ATwinOffTheMapsFreeGroundIsPruned) {
  const double w = 5.0, h = 3.5;
  testing::TestScene ts = testing::rectangle_room(w, h);
  const Scene open = make_scene(ts.map);
  const double cell = 0.1;
  const int nx = 25, ny = 35;  // x in [0, 2.5), y in [0, 3.5)
  ts.map.free_space = Ground(Pose2{}, cell, nx, ny, std::vector<GroundCell>(std::size_t(nx) * ny, GroundCell::Free));
  const Scene grounded = make_scene(ts.map);
  const std::vector<Pose2> ring = ring_b21();
  SimulatorConfig sim;
  sim.dropout = 0.1;
  RelocationConfig config;
  config.threads = 1;
  std::mt19937_64 rng(2718);
  std::uniform_real_distribution<double> x(0.5, 1.9), y(0.5, 3.0), theta(-kPi, kPi);
  for (int trial = 0; trial < 8; ++trial) {
    const Pose2 truth{x(rng), y(rng), theta(rng)};
    const auto obs = scan_observations(ring, simulate_scan(open, ring, truth, sim, rng));
    const RelocationResult both = Relocator(open, config).relocate(obs);
    EXPECT_TRUE(has_pose(both, truth)) << "trial " << trial;
    EXPECT_TRUE(has_pose(both, twin(truth, w, h))) << "trial " << trial;
    const RelocationResult one = Relocator(grounded, config).relocate(obs);
    EXPECT_TRUE(has_pose(one, truth)) << "trial " << trial;
    for (const Solution& s : one.solutions) EXPECT_LT(s.pose.x, 2.5 + kGroundMargin) << "trial " << trial;
    EXPECT_FALSE(has_pose(one, twin(truth, w, h))) << "trial " << trial;
    EXPECT_LT(one.stats.feasible_poses, both.stats.feasible_poses) << "trial " << trial;
  }
}

// The same rectangle with a thin pillar that one or two sonars hear: its twin pose explains
// all returns but those, so Delta = 0 prunes it and Delta = 2 keeps it.
TEST(SolutionSet, DeltaTwoKeepsANearlyAsGoodTwin) {
  const double w = 5.0, h = 3.5;
  testing::TestScene ts = testing::rectangle_room(w, h);
  ts.map.features.push_back({Target::cylinder(V(3.9, 0.9), 0.06), {}});
  const Scene scene = make_scene(ts.map);
  const int pillar = static_cast<int>(ts.map.features.size()) - 1;
  const std::vector<Pose2> ring = ring_b21();
  SimulatorConfig sim;
  sim.dropout = 0.0;
  std::mt19937_64 rng(1618);
  int tested = 0, twins_kept = 0;
  for (int attempt = 0; attempt < 400 && tested < 6; ++attempt) {
    const Pose2 truth = testing::random_pose(ts, rng);
    const auto obs = scan_observations(ring, simulate_scan(scene, ring, truth, sim, rng));
    const auto heard = true_targets(scene, obs, truth, sim.model);
    const int on_pillar = static_cast<int>(std::count(heard.begin(), heard.end(), pillar));
    if (on_pillar < 1 || on_pillar > 2) continue;
    ++tested;
    const DeltaRun d = relocate_both(scene, obs);
    expect_delta_semantics(d, attempt);
    EXPECT_TRUE(has_pose(d.strict, truth)) << "attempt " << attempt;
    EXPECT_TRUE(has_pose(d.loose, truth)) << "attempt " << attempt;
    EXPECT_FALSE(has_pose(d.strict, twin(truth, w, h))) << "attempt " << attempt;
    if (has_pose(d.loose, twin(truth, w, h))) {
      ++twins_kept;
      EXPECT_GT(d.loose.solutions.size(), d.strict.solutions.size());
    }
  }
  ASSERT_EQ(tested, 6);
  EXPECT_GE(twins_kept, 4);
}

}  // namespace
}  // namespace echoloc
