// End to end: seeded random true poses in small maps, B21 scans simulated with 1 cm noise and
// dropped returns, relocated from scratch; the top solution must be the truth.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "data/observations.h"
#include "data/rings.h"
#include "data/simulator.h"
#include "geometry/errors.h"
#include "relocation/relocate.h"
#include "support/datasets.h"
#include "support/identical.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool near_pose(const Pose2& a, const Pose2& b, double xy, double theta) {
  return std::hypot(a.x - b.x, a.y - b.y) <= xy && std::abs(wrap_angle(a.theta - b.theta)) <= theta;
}

// One scan as observations (sensor poses = the ring's mounting poses).
std::vector<Observation> scan_observations(const std::vector<Pose2>& ring,
                                           const std::vector<std::optional<double>>& ranges) {
  std::vector<Observation> obs;
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ranges[i]) obs.push_back({ring[i], *ranges[i], 0, static_cast<int>(i), 0.0});
  return obs;
}

struct Outcome {
  int trials = 0, top1 = 0, any = 0;
};

Outcome run(const testing::TestScene& scene, int trials, unsigned seed, Pose2 (*twin)(const Pose2&) = nullptr,
            int* twin_found = nullptr) {
  const Scene s = make_scene(scene.map);
  SimulatorConfig sim;
  sim.dropout = 0.1;
  RelocationConfig config;
  config.sensor = sim.sensor_model();  // the relocator knows its sonar (one 30-degree cone here)
  const Relocator relocator(s, config);
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(seed);
  Outcome out;
  for (int t = 0; t < trials; ++t) {
    const Pose2 truth = testing::random_pose(scene, rng);
    const auto ranges = simulate_scan(s, ring, truth, sim, rng);
    const auto obs = scan_observations(ring, ranges);
    const RelocationResult r = relocator.relocate(obs);
    ++out.trials;
    bool top = !r.solutions.empty() && near_pose(r.solutions[0].pose, truth, 0.10, 5 * kDeg);
    bool any = false, twin_hit = false;
    for (const Solution& sol : r.solutions) {
      any = any || near_pose(sol.pose, truth, 0.10, 5 * kDeg);
      if (twin) twin_hit = twin_hit || near_pose(sol.pose, twin(truth), 0.10, 5 * kDeg);
    }
    if (twin_found && any && twin_hit) ++*twin_found;
    out.top1 += top;
    out.any += any;
    if (!any && std::getenv("ECHOLOC_VERBOSE")) {
      std::printf("miss truth %.2f %.2f %.1f  echoes %zu  sols %zu", truth.x, truth.y, truth.theta / kDeg, obs.size(),
                  r.solutions.size());
      if (!r.solutions.empty())
        std::printf("  best %.2f %.2f %.1f K=%d", r.solutions[0].pose.x, r.solutions[0].pose.y,
                    r.solutions[0].pose.theta / kDeg, r.solutions[0].matches);
      std::printf("\n");
    }
  }
  return out;
}

TEST(RelocateEndToEnd, LRoomWithPillarAndDisplayCase) {
  const Outcome o = run(testing::l_room(), 50, 11);
  EXPECT_GE(o.top1, 48) << "top-1 " << o.top1 << "/" << o.trials << ", any " << o.any;
}

TEST(RelocateEndToEnd, CorridorWithDoorRecesses) {
  const Outcome o = run(testing::corridor(), 50, 12);
  EXPECT_GE(o.top1, 48) << "top-1 " << o.top1 << "/" << o.trials << ", any " << o.any;
}

TEST(RelocateEndToEnd, RectangleReturnsTruthAndItsTwin) {
  const double w = 5.0, h = 3.5;
  static const auto twin = [](const Pose2& p) {
    return Pose2{5.0 - p.x, 3.5 - p.y, wrap_angle(p.theta + std::numbers::pi)};
  };
  int both = 0;
  const Outcome o = run(testing::rectangle_room(w, h), 50, 13, +twin, &both);
  // 46 (was 48 with r_e = 0.10 m): the 3-sigma gate of this sonar (3 cm) lets the noise cost
  // the truth or its twin a match more often, and Delta 0 then keeps only the other.
  EXPECT_GE(both, 46) << "truth and twin both in " << both << "/" << o.trials << " (truth in " << o.any << ")";
}

// A wide robot (16 sonars on a ring of radius 1 m, up to 2 m apart): the pairing index must
// reach across its ring. With the default max_sensor_spacing (1 m) relocate() refuses the scan
// rather than miss pairings; sized for the ring, it finds the truth.
TEST(RelocateEndToEnd, AWideRingNeedsAndGetsAWiderPairingIndex) {
  const testing::TestScene scene = testing::gallery();
  const Scene s = make_scene(scene.map);
  const std::vector<Pose2> ring = uniform_ring(16, 1.0);
  RelocationConfig narrow;
  narrow.sensor = SimulatorConfig{}.sensor_model();
  RelocationConfig wide = narrow;
  wide.max_sensor_spacing = 2.0;
  const Relocator narrow_relocator(s, narrow), wide_relocator(s, wide);
  std::mt19937_64 rng(21);
  int top1 = 0, trials = 0;
  for (; trials < 20; ++trials) {
    const Pose2 truth = testing::random_pose(scene, rng, 1.3);
    const auto obs = scan_observations(ring, simulate_scan(s, ring, truth, SimulatorConfig{}, rng));
    ASSERT_GE(obs.size(), 6u);
    EXPECT_THROW(narrow_relocator.relocate(obs), InputError);
    const RelocationResult r = wide_relocator.relocate(obs);
    top1 += !r.solutions.empty() && near_pose(r.solutions[0].pose, truth, 0.10, 5 * kDeg);
  }
  EXPECT_GE(top1, 18) << "top-1 " << top1 << "/" << trials;
}

// The pairing index is built as searches need it; built in full first, it answers the same.
TEST(RelocateEndToEnd, TheIndexBuiltInFullOrAsNeededGivesTheSameSolutions) {
  const testing::TestScene scene = testing::corridor();
  const Scene s = make_scene(scene.map);
  const Relocator lazy(s, RelocationConfig{}), eager(s, RelocationConfig{});
  eager.build_index();
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(5);
  for (int t = 0; t < 10; ++t) {
    const auto obs =
        scan_observations(ring, simulate_scan(s, ring, testing::random_pose(scene, rng), SimulatorConfig{}, rng));
    const RelocationResult a = lazy.relocate(obs), b = eager.relocate(obs);
    ASSERT_EQ(a.solutions.size(), b.solutions.size());
    EXPECT_EQ(a.stats.pairings, b.stats.pairings);
    for (std::size_t k = 0; k < a.solutions.size(); ++k) {
      EXPECT_EQ(a.solutions[k].matches, b.solutions[k].matches);
      EXPECT_DOUBLE_EQ(a.solutions[k].pose.x, b.solutions[k].pose.x);
      EXPECT_DOUBLE_EQ(a.solutions[k].pose.theta, b.solutions[k].pose.theta);
    }
  }
}

// Seeds (poses found another way) only bound the search: with the truth and a wrong pose as
// seeds the best solution is the unseeded search's, and no more pairings are tried.
TEST(RelocateEndToEnd, SeedsBoundTheSearchButDoNotChangeItsAnswer) {
  const testing::TestScene scene = testing::corridor();
  const Scene s = make_scene(scene.map);
  RelocationConfig config;
  config.sensor = SimulatorConfig{}.sensor_model();  // the simulated sonar's
  const Relocator relocator(s, config);
  const std::vector<Pose2> ring = ring_b21();
  std::mt19937_64 rng(8);
  for (int t = 0; t < 10; ++t) {
    const Pose2 truth = testing::random_pose(scene, rng);
    const auto obs = scan_observations(ring, simulate_scan(s, ring, truth, SimulatorConfig{}, rng));
    const RelocationResult plain = relocator.relocate(obs);
    ASSERT_FALSE(plain.solutions.empty());
    const Pose2 seeds[] = {truth, {truth.x + 3.0, truth.y, truth.theta + 0.5}};
    Relocator::TreeOptions options;
    options.seeds = seeds;
    options.heading_tolerance = 5 * kDeg;
    const RelocationResult seeded = relocator.relocate(obs, options);
    ASSERT_FALSE(seeded.solutions.empty());
    EXPECT_EQ(seeded.solutions[0].matches, plain.solutions[0].matches);
    EXPECT_TRUE(near_pose(seeded.solutions[0].pose, plain.solutions[0].pose, 0.01, 0.5 * kDeg));
    EXPECT_LE(seeded.stats.pairings, plain.stats.pairings);
  }
}

// Twenty scans of the corridor with door recesses at seeded random poses, realistic sonar
// (multipath and misses leave near-best places), and a relocator with the thesis's fixed r_e:
// with the noise model's 3-sigma gate a trial pose matches fewer returns before refinement, and
// one that refinement would have raised above the best can fall below a Delta-0 search's N (the
// pigeonhole bound counts step-3 matches).
struct NearBestCorridor {
  static RelocationConfig fixed_gate() {
    RelocationConfig config;
    config.range_tolerance = 0.10;
    return config;
  }
  const testing::TestScene scene = testing::corridor();
  const Relocator relocator{make_scene(scene.map), fixed_gate()};
  std::vector<std::vector<Observation>> scans;
  NearBestCorridor() {
    const std::vector<Pose2> ring = ring_b21();
    std::mt19937_64 rng(9);
    for (int t = 0; t < 20; ++t) {
      const Pose2 truth = testing::random_pose(scene, rng);
      scans.push_back(
          scan_observations(ring, simulate_scan(relocator.scene(), ring, truth, SimulatorConfig::realistic(), rng)));
    }
  }
};

// A search's own Delta (here 2) keeps its near-best solutions too: every solution of the
// config's Delta = 0 is among them, and each has at least best - 2 matches.
TEST(RelocateEndToEnd, ASearchsOwnDeltaKeepsTheNearBest) {
  const NearBestCorridor corridor;
  const Relocator& relocator = corridor.relocator;
  int wider = 0;
  for (const std::vector<Observation>& obs : corridor.scans) {
    const RelocationResult exact = relocator.relocate(obs);
    Relocator::TreeOptions options;
    options.delta = 2;
    const RelocationResult near = relocator.relocate(obs, options);
    if (exact.solutions.empty()) continue;
    ASSERT_FALSE(near.solutions.empty());
    EXPECT_EQ(near.solutions[0].matches, exact.solutions[0].matches);
    for (const Solution& e : exact.solutions)
      EXPECT_TRUE(std::any_of(near.solutions.begin(), near.solutions.end(),
                              [&](const Solution& n) { return near_pose(n.pose, e.pose, 0.2, 10 * kDeg); }));
    for (const Solution& n : near.solutions) EXPECT_GE(n.matches, near.solutions[0].matches - 2);
    wider += near.solutions.size() > exact.solutions.size();
  }
  EXPECT_GE(wider, 3);
  Relocator::TreeOptions negative;
  negative.delta = -1;
  EXPECT_THROW(relocator.relocate(std::vector<Observation>{}, negative), ConfigError);
}

// A rival search (TreeOptions::rival) keeps only places elsewhere than the one it rivals, with
// at least the matches asked for. In the rectangle room the truth's 180-degree twin explains as
// much as the truth: a rival search around the truth finds it. In the corridor with door
// recesses (realistic sonar: near-best look-alikes), wherever the search with Delta 2 keeps a
// place elsewhere with at least best - 2 matches, a rival search for best - 2 finds one too;
// asking for more than the best explains finds nothing, as the exhaustive search above says; and
// asking for fewer than a solution needs finds places that explain that few.
TEST(RelocateEndToEnd, ARivalSearchFindsThePlacesElsewhereThatExplainAsMuch) {
  const Pose2 none{0.0, 0.0, 0.0};
  const auto rival_search = [&](const Pose2& around, int at_least) {
    Relocator::TreeOptions options;
    options.rival = Relocator::TreeOptions::Rival{around, 0.5, 20 * kDeg, at_least};
    return options;
  };
  const auto elsewhere = [](const Solution& s, const Pose2& p) { return !near_pose(s.pose, p, 0.5, 20 * kDeg); };
  {
    const testing::TestScene room = testing::rectangle_room(5.0, 3.5);
    const Scene s = make_scene(room.map);
    RelocationConfig config;
    config.sensor = SimulatorConfig{}.sensor_model();
    const Relocator relocator(s, config);
    const std::vector<Pose2> ring = ring_b21();
    std::mt19937_64 rng(13);
    int twins = 0;
    for (int t = 0; t < 10; ++t) {
      const Pose2 truth = testing::random_pose(room, rng);
      const Pose2 twin{5.0 - truth.x, 3.5 - truth.y, wrap_angle(truth.theta + std::numbers::pi)};
      const auto obs = scan_observations(ring, simulate_scan(s, ring, truth, SimulatorConfig{}, rng));
      const RelocationResult plain = relocator.relocate(obs);
      if (plain.solutions.empty() || near_pose(truth, twin, 0.5, 20 * kDeg)) continue;
      const RelocationResult r = relocator.relocate(obs, rival_search(truth, plain.solutions[0].matches - 1));
      ASSERT_FALSE(r.solutions.empty()) << t;
      for (const Solution& found : r.solutions) EXPECT_TRUE(elsewhere(found, truth)) << t;
      twins += near_pose(r.solutions[0].pose, twin, 0.10, 5 * kDeg);
    }
    EXPECT_GE(twins, 8);
  }
  const NearBestCorridor corridor;
  const Relocator& relocator = corridor.relocator;
  int rivals = 0;
  for (std::size_t t = 0; t < corridor.scans.size(); ++t) {
    const std::vector<Observation>& obs = corridor.scans[t];
    Relocator::TreeOptions near_best;
    near_best.delta = 2;
    const RelocationResult near = relocator.relocate(obs, near_best);
    if (near.solutions.empty()) continue;
    const Solution& best = near.solutions[0];
    const int at_least = best.matches - 2;
    const bool exists = std::any_of(near.solutions.begin(), near.solutions.end(), [&](const Solution& n) {
      return elsewhere(n, best.pose) && n.matches >= at_least;
    });
    const RelocationResult r = relocator.relocate(obs, rival_search(best.pose, at_least));
    for (const Solution& found : r.solutions) {
      EXPECT_TRUE(elsewhere(found, best.pose)) << t;
      EXPECT_GE(found.matches, at_least) << t;
    }
    if (exists) {
      EXPECT_FALSE(r.solutions.empty()) << t;
    }
    rivals += exists;
    EXPECT_TRUE(relocator.relocate(obs, rival_search(none, best.matches + 1)).solutions.empty()) << t;
    // Below the config's N (6): places explaining three returns, all elsewhere.
    const RelocationResult few = relocator.relocate(obs, rival_search(best.pose, 3));
    ASSERT_FALSE(few.solutions.empty()) << t;
    for (const Solution& found : few.solutions) {
      EXPECT_TRUE(elsewhere(found, best.pose)) << t;
      EXPECT_GE(found.matches, 3) << t;
    }
  }
  EXPECT_GE(rivals, 3);
  Relocator::TreeOptions negative = rival_search(none, 6);
  negative.rival->radius = -1.0;
  EXPECT_THROW(relocator.relocate(std::vector<Observation>{}, negative), ConfigError);
  EXPECT_THROW(relocator.relocate(std::vector<Observation>{}, rival_search(none, 2)), ConfigError);
}

// A search from pairs of the first few returns only (TreeOptions::generators, a hypothesis
// generator) tries half the pairings of the exhaustive search where the best pose explains
// about half a scan, and still finds the truth as often (14 of 16): scans of the shipped
// building5 drive (24 sonars, realistic sonar, 120 x 60 m), every 25th frame. With as many
// generators as returns, it is the exhaustive search.
TEST(RelocateEndToEnd, AFewGeneratorsFindTheTruthWithFarFewerPairings) {
  const testing::Dataset d = testing::shipped_dataset("building5", "drive");
  const Relocator relocator(make_scene(d.map), d.config);
  int exhaustive_right = 0, few_right = 0;
  long long exhaustive_pairings = 0, few_pairings = 0;
  for (int frame = 9; frame < static_cast<int>(d.log.frames.size()); frame += 25) {
    const Pose2 truth = *d.log.frames[frame].truth;
    const std::vector<Observation> obs = observations(d.log, frame, frame);
    const RelocationResult exhaustive = relocator.relocate(obs);
    Relocator::TreeOptions options;
    options.generators = 6;
    const RelocationResult few = relocator.relocate(obs, options);
    const auto right = [&](const RelocationResult& r) {
      return !r.solutions.empty() && near_pose(r.solutions[0].pose, truth, 0.1, 5 * kDeg);
    };
    exhaustive_right += right(exhaustive);
    few_right += right(few);
    exhaustive_pairings += exhaustive.stats.pairings;
    few_pairings += few.stats.pairings;
    if (frame == 284) {
      options.generators = static_cast<int>(obs.size());
      testing::expect_identical(relocator.relocate(obs, options), exhaustive);
    }
  }
  EXPECT_GE(exhaustive_right, 13);
  EXPECT_GE(few_right, exhaustive_right - 1);
  EXPECT_LT(few_pairings * 5, exhaustive_pairings * 3);  // measured: 1.60 M against 3.23 M
  for (const int bad : {-1, 1}) {
    Relocator::TreeOptions options;
    options.generators = bad;
    EXPECT_THROW(relocator.relocate(std::vector<Observation>{}, options), ConfigError);
  }
}

// A search told what each return heard (TreeOptions::heard; a segment takes it from its local
// map) pairs a return heard from a wall with plane faces only and one heard from a corner or
// an edge with the other faces. With the simulator's own labels it finds the truth as often
// as the full search does (12 of 12), from a quarter of the pairings; with every label swapped
// (walls called points, points walls) it rarely can, the control that shows the labels decide
// the pairings.
// Seeded random poses in a grid of 3 x 2 rooms, 24 sonars, 10 % drop-outs.
TEST(RelocateEndToEnd, PairingReturnsByWhatTheyHeardFindsTheTruthWithFewerPairings) {
  using Heard = Relocator::TreeOptions::Heard;
  const testing::TestScene scene = testing::room_grid(3, 2);
  const Scene s = make_scene(scene.map);
  const Relocator relocator(s, RelocationConfig{});
  const std::vector<Pose2> ring = ring_b21();
  SimulatorConfig noisy;
  noisy.dropout = 0.1;
  const Simulator sim(s, noisy);
  std::mt19937_64 rng(2026);
  int trials = 0, full_right = 0, heard_right = 0, swapped_right = 0;
  long long full_pairings = 0, heard_pairings = 0;
  for (int t = 0; t < 12; ++t) {
    const Pose2 truth = testing::random_pose(scene, rng);
    const std::vector<SimulatedEcho> echoes = sim.scan_detailed(ring, truth, rng);
    std::vector<Observation> obs;
    std::vector<Heard> heard, swapped;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (!echoes[i].range) continue;
      obs.push_back({ring[i], *echoes[i].range, 0, static_cast<int>(i), 0.0});
      ASSERT_EQ(echoes[i].kind, EchoKind::Direct);
      const bool wall = sim.scene().targets()[echoes[i].target].type == TargetType::Plane;
      heard.push_back(wall ? Heard::Plane : Heard::Point);
      swapped.push_back(wall ? Heard::Point : Heard::Plane);
    }
    const auto right = [&](const RelocationResult& r) {
      return !r.solutions.empty() && near_pose(r.solutions[0].pose, truth, 0.10, 5 * kDeg);
    };
    const RelocationResult full = relocator.relocate(obs);
    Relocator::TreeOptions options;
    options.heard = heard;
    const RelocationResult by_heard = relocator.relocate(obs, options);
    options.heard = swapped;
    const RelocationResult by_swapped = relocator.relocate(obs, options);
    ++trials;
    full_right += right(full);
    heard_right += right(by_heard);
    swapped_right += right(by_swapped);
    full_pairings += full.stats.pairings;
    heard_pairings += by_heard.stats.pairings;
  }
  EXPECT_GE(full_right, trials - 1);
  EXPECT_GE(heard_right, full_right);
  EXPECT_LE(swapped_right * 4, trials);                                                            // measured: 1 of 12
  EXPECT_LT(heard_pairings * 3, full_pairings) << heard_pairings << " against " << full_pairings;  // 98 k against 376 k
  // One label per return, or none.
  Relocator::TreeOptions short_list;
  const std::vector<Heard> one{Heard::Plane};
  short_list.heard = one;
  const std::vector<Observation> two{{ring[0], 2.0, 0, 0, 0.0}, {ring[1], 2.0, 0, 1, 0.0}};
  EXPECT_THROW(relocator.relocate(two, short_list), InputError);
}

// With several threads the tree splits each pair of returns' faces into blocks (maps of 256
// faces or more) and refines their poses in search order: the result is the one-thread
// search's bit for bit. Realistic sonar in the 250 m corridor: three single scans and a window
// of three frames searched whole, then each again for a rival of its best.
TEST(RelocateEndToEnd, TheTreeSearchIsIdenticalForAnyThreadCount) {
  const testing::Dataset d = testing::shipped_dataset("infinite_corridor", "drive");
  ASSERT_GE(d.map.features.size(), 256u);  // the split applies
  std::vector<std::vector<Observation>> inputs;
  for (const int last : {309, 809, 1309}) inputs.push_back(observations(d.log, last, last));
  inputs.push_back(observations(d.log, 1307, 1309));
  std::vector<RelocationResult> one;
  for (const int threads : {1, 2, 3, 8}) {
    RelocationConfig config = d.config;
    config.threads = threads;
    const Relocator relocator(make_scene(d.map), config);
    // The rival searches (after the plain ones) with one and two threads only: they cost more.
    for (std::size_t k = 0; k < (threads <= 2 ? 2 : 1) * inputs.size(); ++k) {
      Relocator::TreeOptions options;
      if (k >= inputs.size()) {
        const Solution& best = one[k - inputs.size()].solutions.front();
        options.rival = Relocator::TreeOptions::Rival{best.pose, 0.5, 0.35, std::max(3, best.matches - 3)};
      }
      const RelocationResult r = relocator.relocate(inputs[k % inputs.size()], options);
      if (threads == 1) {
        if (k < inputs.size()) {
          ASSERT_FALSE(r.solutions.empty());
        }
        one.push_back(r);
        continue;
      }
      const RelocationResult& a = one[k];
      SCOPED_TRACE(std::to_string(threads) + " threads, search " + std::to_string(k));
      testing::expect_identical(a, r);
      EXPECT_EQ(a.stats.pairings, r.stats.pairings);
      EXPECT_EQ(a.stats.constraint_passed, r.stats.constraint_passed);
      EXPECT_EQ(a.stats.trial_poses, r.stats.trial_poses);
      EXPECT_EQ(a.stats.feasible_poses, r.stats.feasible_poses);
    }
  }
}

}  // namespace
}  // namespace echoloc
