// Map-vs-map alignment (relocation/align.h): the Ceres residuals against central differences,
// seeded trials on a synthetic corridor, self-alignment, a symmetric room, config errors.
#include "relocation/align.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/errors.h"
#include "relocation/align_features.h"
#include "relocation/align_refine.h"
#include "relocation/stacked_cost.h"
#include "support/jacobians.h"

namespace echoloc {
namespace {

using Eigen::Vector2d;
constexpr double kDeg = std::numbers::pi / 180.0;

bool near_pose(const Pose2& a, const Pose2& b, double metres, double radians) {
  return std::hypot(a.x - b.x, a.y - b.y) <= metres && std::abs(wrap_angle(a.theta - b.theta)) <= radians;
}

// ------------------------------------------------------------- the global index's bitmap

// The point bitmap is exact: wherever a global point lies within `near` of a query (at any
// distance up to a hair inside it), point_near says so; and it is selective: far from every
// point it says no. Maps of a few metres and of 40 km (coarser cells, the bitmap's cap).
TEST(AlignIndex, ThePointBitmapNeverHidesAPointWithinTolerance) {
  std::mt19937 rng(11);
  for (const double extent : {6.0, 40000.0}) {
    std::uniform_real_distribution<double> u(0.0, extent), unit(-1.0, 1.0), angle(-3.2, 3.2);
    const double near = 0.15;
    std::vector<alignment::Item> items;
    for (int k = 0; k < 60; ++k) {
      alignment::Item it;
      it.type = std::array{TargetType::Corner, TargetType::Edge, TargetType::Cylinder, TargetType::Plane}[k % 4];
      it.a = it.b = Vector2d(u(rng), u(rng));
      it.radius = it.type == TargetType::Cylinder ? 0.2 : 0.0;
      if (it.plane()) {
        it.b = it.a + Vector2d(1.0, 0.5);
        it.length = (it.b - it.a).norm();
        it.dir = (it.b - it.a) / it.length;
      }
      items.push_back(it);
    }
    const alignment::GlobalIndex index(items, 5.0, 15.0 * kDeg, near, 1.0);
    const auto within = [&](const Vector2d& q) {
      return std::any_of(items.begin(), items.end(),
                         [&](const alignment::Item& it) { return !it.plane() && (q - it.a).norm() <= near; });
    };
    int queries = 0, said_no = 0, far = 0;
    for (const alignment::Item& it : items) {
      if (it.plane()) continue;
      for (int k = 0; k < 2000; ++k) {
        // Up to a hair inside the tolerance, in any direction, and now and then axis-aligned.
        const double a = k % 8 == 0 ? (k / 8 % 4) * std::numbers::pi / 2 : angle(rng);
        const double r = near * (k % 3 == 0 ? 1.0 - 1e-12 : std::abs(unit(rng)));
        const Vector2d q = it.a + r * Vector2d(std::cos(a), std::sin(a));
        ++queries;
        if (within(q)) {
          EXPECT_TRUE(index.point_near(q)) << "extent " << extent << " query " << q.transpose();
        }
      }
    }
    for (int k = 0; k < 20000; ++k) {
      const Vector2d q(u(rng), u(rng));
      const bool point = within(q), said = index.point_near(q);
      if (point) {
        EXPECT_TRUE(said);
      }
      far += !point;
      said_no += !said;
    }
    EXPECT_GT(queries, 0);
    if (extent < 100.0) {
      EXPECT_GT(said_no, far / 2) << "a bitmap that says yes everywhere hides nothing";
    }
    EXPECT_FALSE(index.point_near(Vector2d(-1e6, 0.0)));  // outside the map
  }
}

// ------------------------------------------------------------------ (a) cost functions

TEST(AlignCost, AutodiffJacobiansMatchCentralDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0), angle(-3.1, 3.1);
  for (int trial = 0; trial < 20; ++trial) {
    const double pose[3] = {u(rng), u(rng), angle(rng)};
    const Vector2d p(u(rng), u(rng)), q(u(rng), u(rng));
    const StackedCost<alignment::PointToPointError, 2> point({{p, q}}, nullptr);
    testing::expect_jacobian_matches_central_differences(point, pose, "point");

    const double a = angle(rng);
    const Vector2d n(std::cos(a), std::sin(a));
    const StackedCost<alignment::PointToLineError, 1> line({{p, n, u(rng)}}, nullptr);
    testing::expect_jacobian_matches_central_differences(line, pose, "line");
  }
}

TEST(AlignCost, ResidualsVanishAtTheTruePose) {
  const Pose2 truth{1.0, -2.0, 0.7};
  const Vector2d p(0.3, 2.0);
  const double pose[3] = {truth.x, truth.y, truth.theta};
  double r[2];
  ASSERT_TRUE(alignment::PointToPointError(p, truth.transform(p))(pose, r));
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  // The line through truth(p) with normal n.
  const Vector2d n(0.6, 0.8);
  ASSERT_TRUE(alignment::PointToLineError(p, n, n.dot(truth.transform(p)))(pose, r));
  EXPECT_NEAR(r[0], 0.0, 1e-12);
}

TEST(AlignRefine, RecoversAPoseFromExactTerms) {
  const Pose2 truth{3.0, 1.0, -0.4};
  std::vector<alignment::PointTerm> points;
  for (const Vector2d& p : {Vector2d(0, 0), Vector2d(2, 1), Vector2d(-1, 3)}) {
    points.push_back({p, truth.transform(p)});
  }
  const Vector2d n(0.0, 1.0);
  std::vector<alignment::LineTerm> lines;
  for (const Vector2d& e : {Vector2d(4, -1), Vector2d(6, -1.5)}) {
    lines.push_back({e, n, n.dot(truth.transform(e))});
  }
  for (double scale : {0.0, 0.05}) {
    const Pose2 refined = alignment::refine_pose({3.1, 0.9, -0.35}, points, lines, scale);
    EXPECT_TRUE(near_pose(refined, truth, 1e-6, 1e-6)) << refined.x << " " << refined.y;
  }
}

// ------------------------------------------------------------------------ synthetic maps

void add(FeatureMap& map, Target t) { map.features.push_back({std::move(t), {}}); }

// A ~60 m corridor, 2.4 m wide along x: both walls broken by door recesses (a convex edge at
// each jamb, a concave corner at each back corner) and a few side openings (two walls leading
// away), closed by end walls; a few columns. The layout is drawn from a fixed seed, so the
// spacing and sizes are irregular (a corridor with exactly repeated doors is ambiguous).
FeatureMap corridor() {
  std::mt19937 rng(20240611);
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  FeatureMap m;
  m.name = "corridor";
  const double length = 60.0, width = 2.4;
  for (int side = 0; side < 2; ++side) {
    const double y0 = side == 0 ? 0.0 : width, out = side == 0 ? -1.0 : 1.0;
    double x = 0.0, jamb = uniform(1.5, 3.0);
    while (true) {
      const double w = uniform(0.8, 1.4);
      if (jamb + w > length - 1.0) break;
      add(m, Target::plane({x, y0}, {jamb, y0}));
      add(m, Target::edge({jamb, y0}));
      add(m, Target::edge({jamb + w, y0}));
      if (uniform(0.0, 1.0) < 0.15) {  // side opening
        add(m, Target::plane({jamb, y0}, {jamb, y0 + out * 3.0}));
        add(m, Target::plane({jamb + w, y0}, {jamb + w, y0 + out * 3.0}));
      } else {  // door recess
        const double d = uniform(0.15, 0.5);
        add(m, Target::plane({jamb, y0}, {jamb, y0 + out * d}));
        add(m, Target::plane({jamb, y0 + out * d}, {jamb + w, y0 + out * d}));
        add(m, Target::plane({jamb + w, y0 + out * d}, {jamb + w, y0}));
        add(m, Target::corner({jamb, y0 + out * d}));
        add(m, Target::corner({jamb + w, y0 + out * d}));
      }
      x = jamb + w;
      jamb = x + uniform(2.0, 4.5);
    }
    add(m, Target::plane({x, y0}, {length, y0}));
  }
  add(m, Target::plane({0.0, 0.0}, {0.0, width}));
  add(m, Target::plane({length, 0.0}, {length, width}));
  for (const Vector2d& c : {Vector2d(0, 0), Vector2d(0, width), Vector2d(length, 0), Vector2d(length, width)}) {
    add(m, Target::corner(c));
  }
  for (int k = 0; k < 6; ++k) {
    const double x = 5.0 + 9.0 * k + uniform(-2.0, 2.0);
    add(m, Target::cylinder({x, k % 2 == 0 ? 0.45 : width - 0.45}, uniform(0.12, 0.3)));
  }
  return m;
}

// The part of segment ab inside the circle (centre, radius), as parameters t0 <= t1 in [0, 1];
// false if none.
bool clip_to_circle(const Vector2d& a, const Vector2d& b, const Vector2d& centre, double radius, double& t0,
                    double& t1) {
  const Vector2d d = b - a, f = a - centre;
  const double qa = d.squaredNorm(), qb = 2.0 * f.dot(d), qc = f.squaredNorm() - radius * radius;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc <= 0.0) return false;
  t0 = std::max(0.0, (-qb - std::sqrt(disc)) / (2.0 * qa));
  t1 = std::min(1.0, (-qb + std::sqrt(disc)) / (2.0 * qa));
  return t1 > t0;
}

struct Trial {
  FeatureMap local;
  Pose2 truth;  // the local map's origin in the global frame
};

// A sub-map of the features within `radius` of a point of the corridor (planes clipped to the
// circle), 20 % of them dropped, 2 cm noise, 10 % spurious features, in the frame `truth`.
Trial cut_local_map(const FeatureMap& global, std::mt19937& rng, double radius = 8.0) {
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::normal_distribution<double> noise(0.0, 0.02);
  const Vector2d centre(uniform(8.0, 52.0), uniform(0.4, 2.0));

  std::vector<Target> kept;
  for (const Feature& f : global.features) {
    const Target& t = f.target;
    if (t.type != TargetType::Plane) {
      if ((t.a - centre).norm() <= radius) kept.push_back(t);
      continue;
    }
    double t0, t1;
    if (!clip_to_circle(t.a, t.b, centre, radius, t0, t1)) continue;
    const Vector2d a = t.a + t0 * (t.b - t.a), b = t.a + t1 * (t.b - t.a);
    if ((b - a).norm() >= 0.3) kept.push_back(Target::plane(a, b));
  }
  std::shuffle(kept.begin(), kept.end(), rng);
  const std::size_t n = kept.size();
  kept.resize(n - std::size_t(std::lround(0.2 * double(n))));  // drop 20 %
  for (Target& t : kept) {
    t.a += Vector2d(noise(rng), noise(rng));
    if (t.type == TargetType::Plane) t.b += Vector2d(noise(rng), noise(rng));
    if (t.type == TargetType::Cylinder) t.radius = std::max(0.05, t.radius + noise(rng));
  }
  const int spurious = int(std::lround(0.1 * double(n)));
  for (int k = 0; k < spurious; ++k) {
    const double r = radius * std::sqrt(uniform(0.0, 1.0)), phi = uniform(-3.14159, 3.14159);
    const Vector2d p = centre + r * Vector2d(std::cos(phi), std::sin(phi));
    const double kind = uniform(0.0, 1.0);
    if (kind < 0.4) {
      const double len = uniform(0.5, 2.0), dir = uniform(-3.14159, 3.14159);
      kept.push_back(Target::plane(p, p + len * Vector2d(std::cos(dir), std::sin(dir))));
    } else if (kind < 0.7) {
      kept.push_back(Target::corner(p));
    } else if (kind < 0.9) {
      kept.push_back(Target::edge(p));
    } else {
      kept.push_back(Target::cylinder(p, uniform(0.1, 0.3)));
    }
  }
  std::shuffle(kept.begin(), kept.end(), rng);

  Trial trial;
  trial.truth = {centre.x() + uniform(-2.0, 2.0), centre.y() + uniform(-2.0, 2.0),
                 uniform(-std::numbers::pi, std::numbers::pi)};
  trial.local.name = "local";
  for (Target t : kept) {
    t.a = trial.truth.inverse_transform(t.a);
    t.b = trial.truth.inverse_transform(t.b);
    add(trial.local, std::move(t));
  }
  return trial;
}

// -------------------------------------------------------------------- (b) corridor trials

TEST(Align, CorridorSubMapsCutAtRandomAreFoundWhereTheyWereCut) {
  const FeatureMap global = corridor();
  ASSERT_GT(global.features.size(), 180u);
  int successes = 0, local_features = 0;
  SearchStats stats;
  double total_ms = 0.0, worst_ms = 0.0, cpu_ms = 0.0;
  const int trials = 100;
  for (int seed = 0; seed < trials; ++seed) {
    std::mt19937 rng(1000 + seed);
    const Trial trial = cut_local_map(global, rng);
    local_features += int(trial.local.features.size());
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    const RelocationResult result = align(global, trial.local);
    cpu_ms += 1000.0 * double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_ms += ms;
    stats.pairings += result.stats.pairings;
    stats.constraint_passed += result.stats.constraint_passed;
    stats.trial_poses += result.stats.trial_poses;
    stats.feasible_poses += result.stats.feasible_poses;
    stats.refined += result.stats.refined;
    worst_ms = std::max(worst_ms, ms);
    const bool found =
        !result.solutions.empty() && near_pose(result.solutions.front().pose, trial.truth, 0.10, 3.0 * kDeg);
    successes += found;
    if (!found) {
      std::cout << "trial " << seed << ": truth " << trial.truth.x << " " << trial.truth.y << " " << trial.truth.theta
                << ", " << result.solutions.size() << " solutions";
      if (!result.solutions.empty()) {
        const Solution& s = result.solutions.front();
        std::cout << ", top " << s.pose.x << " " << s.pose.y << " " << s.pose.theta << " K " << s.matches << " rms "
                  << s.rms;
      }
      std::cout << "\n";
    }
  }
  std::cout << "corridor: " << global.features.size() << " features; local maps " << local_features / trials
            << " features on average; " << successes << "/" << trials << " found; " << total_ms / trials
            << " ms mean wall time (" << cpu_ms / trials << " ms CPU), " << worst_ms << " ms worst\n"
            << "per trial: " << stats.pairings / trials << " pairings, " << stats.constraint_passed / trials
            << " passed the binary constraints, " << stats.trial_poses / trials << " trial poses, "
            << stats.feasible_poses / trials << " feasible, " << stats.refined / trials << " refinements\n";
  RecordProperty("mean_ms", std::to_string(total_ms / trials));
  EXPECT_GE(successes, 95);
}

TEST(Align, ThePigeonholeBoundFindsTheSameCorridorPlacesFromFewerPairings) {
  // spare_features = 2: pairs among the first n - N + 4 local features only. The local maps here
  // are in random order (a sonar local map's comes best-supported first).
  const FeatureMap global = corridor();
  AlignConfig bounded;
  bounded.spare_features = 2;
  int found[2] = {0, 0};
  long long pairings[2] = {0, 0};
  const int trials = 40;
  for (int seed = 0; seed < trials; ++seed) {
    std::mt19937 rng(5000 + seed);
    const Trial trial = cut_local_map(global, rng);
    for (int k = 0; k < 2; ++k) {
      const RelocationResult result = align(global, trial.local, k == 0 ? AlignConfig{} : bounded);
      pairings[k] += result.stats.pairings;
      found[k] += !result.solutions.empty() && near_pose(result.solutions.front().pose, trial.truth, 0.10, 3.0 * kDeg);
    }
  }
  std::cout << "every pair: " << found[0] << "/" << trials << ", " << pairings[0] / trials
            << " pairings a trial; pigeonhole bound: " << found[1] << "/" << trials << ", " << pairings[1] / trials
            << "\n";
  EXPECT_GE(found[0], 37);
  EXPECT_GE(found[1], found[0] - 1);
  EXPECT_LT(5 * pairings[1], pairings[0]);
}

TEST(Align, SolutionsAreConsistentMatches) {
  const FeatureMap global = corridor();
  std::mt19937 rng(42);
  const Trial trial = cut_local_map(global, rng);
  const RelocationResult result = align(global, trial.local);
  ASSERT_FALSE(result.solutions.empty());
  EXPECT_TRUE(result.complete);
  EXPECT_GT(result.stats.refined, 0);
  EXPECT_LE(result.stats.constraint_passed, result.stats.pairings);
  for (std::size_t k = 1; k < result.solutions.size(); ++k) {
    EXPECT_GE(result.solutions[k - 1].matches, result.solutions[k].matches);
  }
  const Solution& best = result.solutions.front();
  EXPECT_EQ(best.matches, int(best.assignment.size()));
  std::vector<int> targets;
  double sum = 0.0;
  for (std::size_t k = 0; k < best.assignment.size(); ++k) {
    const Match& m = best.assignment[k];
    if (k > 0) {
      EXPECT_LT(best.assignment[k - 1].observation, m.observation);
    }
    EXPECT_EQ(trial.local.features[m.observation].target.type, global.features[m.target].target.type);
    EXPECT_LE(m.residual, AlignConfig{}.position_tolerance);
    targets.push_back(m.target);
    sum += m.residual * m.residual;
  }
  std::sort(targets.begin(), targets.end());
  EXPECT_EQ(std::adjacent_find(targets.begin(), targets.end()), targets.end()) << "one-to-one";
  EXPECT_NEAR(best.rms, std::sqrt(sum / best.matches), 1e-12);
  EXPECT_LT(best.rms, 0.05);
}

// -------------------------------------------------------------------- (c) self-alignment

TEST(Align, AMapAlignedToItselfGivesTheIdentity) {
  const FeatureMap map = corridor();
  const RelocationResult result = align(map, map);
  ASSERT_FALSE(result.solutions.empty());
  const Solution& best = result.solutions.front();
  EXPECT_TRUE(near_pose(best.pose, Pose2{}, 1e-6, 1e-6)) << best.pose.x << " " << best.pose.y << " " << best.pose.theta;
  EXPECT_EQ(best.matches, int(map.features.size()));
  EXPECT_LT(best.rms, 1e-6);
  for (const Match& m : best.assignment) EXPECT_EQ(m.observation, m.target);
}

// ------------------------------------------------------------------ (d) symmetric rectangle

TEST(Align, ASymmetricRoomGivesTheIdentityAndItsHalfTurnTwin) {
  // A 4 m x 2.5 m room with its lower-left corner at (1, 2): walls and concave corners.
  FeatureMap room;
  const Vector2d c[4] = {{1.0, 2.0}, {5.0, 2.0}, {5.0, 4.5}, {1.0, 4.5}};
  for (int k = 0; k < 4; ++k) {
    add(room, Target::plane(c[k], c[(k + 1) % 4]));
    add(room, Target::corner(c[k]));
  }
  const RelocationResult result = align(room, room);
  ASSERT_EQ(result.solutions.size(), 2u);
  // A half turn about the room's centre (3, 3.25): p -> 2 * centre - p.
  const Pose2 identity{}, twin{6.0, 6.5, std::numbers::pi};
  int identities = 0, twins = 0;
  for (const Solution& s : result.solutions) {
    EXPECT_EQ(s.matches, 8);
    EXPECT_LT(s.rms, 1e-6);
    identities += near_pose(s.pose, identity, 1e-6, 1e-6);
    twins += near_pose(s.pose, twin, 1e-6, 1e-6);
  }
  EXPECT_EQ(identities, 1);
  EXPECT_EQ(twins, 1);
}

TEST(Align, PlanesAloneFixThePose) {
  // Only walls: pose from pairs of crossing planes.
  FeatureMap global, local;
  const Vector2d c[5] = {{0.0, 0.0}, {6.0, 0.0}, {6.0, 3.0}, {2.5, 4.0}, {0.0, 4.0}};
  for (int k = 0; k < 5; ++k) add(global, Target::plane(c[k], c[(k + 1) % 5]));
  const Pose2 truth{2.0, 1.0, 0.5};
  for (const Feature& f : global.features) {
    add(local, Target::plane(truth.inverse_transform(f.target.a), truth.inverse_transform(f.target.b)));
  }
  const RelocationResult result = align(global, local);
  ASSERT_FALSE(result.solutions.empty());
  EXPECT_TRUE(near_pose(result.solutions.front().pose, truth, 1e-6, 1e-6));
  EXPECT_EQ(result.solutions.front().matches, 5);
}

TEST(Align, CylindersMatchOnlySimilarRadii) {
  FeatureMap global, local;
  const Vector2d c[4] = {{0.0, 0.0}, {3.0, 0.5}, {1.0, 4.0}, {5.0, 3.0}};
  for (const Vector2d& p : c) add(global, Target::cylinder(p, 0.2));
  for (const Vector2d& p : c) add(local, Target::cylinder(p, 0.2));
  EXPECT_FALSE(align(global, local).solutions.empty());
  for (Feature& f : local.features) f.target.radius = 0.5;
  EXPECT_TRUE(align(global, local).solutions.empty());
}

TEST(Align, CornersMatchEdgesOnlyWhenAllowed) {
  FeatureMap global, local;
  const Vector2d c[4] = {{0.0, 0.0}, {3.0, 0.5}, {1.0, 4.0}, {5.0, 3.0}};
  for (const Vector2d& p : c) add(global, Target::corner(p));
  for (const Vector2d& p : c) add(local, Target::edge(p));
  EXPECT_TRUE(align(global, local).solutions.empty());
  AlignConfig config;
  config.corner_matches_edge = true;
  const RelocationResult result = align(global, local, config);
  ASSERT_FALSE(result.solutions.empty());
  EXPECT_TRUE(near_pose(result.solutions.front().pose, Pose2{}, 1e-6, 1e-6));
  EXPECT_EQ(result.solutions.front().matches, 4);
}

TEST(Align, AnExpiredDeadlineMarksTheResultIncomplete) {
  const FeatureMap global = corridor();
  std::mt19937 rng(3);
  const Trial trial = cut_local_map(global, rng);
  AlignConfig config;
  config.deadline_ms = 1e-9;
  const RelocationResult result = align(global, trial.local, config);
  EXPECT_FALSE(result.complete);
}

// A caller's own deadline (a segment's) stops an Aligner too, and only a passed one does.
TEST(Align, AnAlignerStopsAtItsCallersDeadline) {
  const FeatureMap global = corridor();
  std::mt19937 rng(5);
  const Trial trial = cut_local_map(global, rng);
  const Aligner aligner(global);
  const RelocationResult unbounded = aligner.align(trial.local);
  EXPECT_TRUE(unbounded.complete);
  ASSERT_FALSE(unbounded.solutions.empty());
  const auto now = std::chrono::steady_clock::now();
  const RelocationResult late = aligner.align(trial.local, now - std::chrono::milliseconds(1));
  EXPECT_FALSE(late.complete);
  EXPECT_TRUE(late.solutions.empty()) << "stopped before its first pair";
  const RelocationResult ample = aligner.align(trial.local, now + std::chrono::hours(1));
  EXPECT_TRUE(ample.complete);
  ASSERT_EQ(ample.solutions.size(), unbounded.solutions.size());
  EXPECT_EQ(ample.solutions.front().pose.x, unbounded.solutions.front().pose.x);
}

// ------------------------------------------------------------------------ (e) bad input

TEST(Align, InvalidConfigsThrowConfigError) {
  FeatureMap map;
  add(map, Target::corner({0, 0}));
  add(map, Target::corner({1, 0}));
  const auto bad = [&](auto edit) {
    AlignConfig config;
    edit(config);
    EXPECT_THROW(align(map, map, config), ConfigError);
  };
  bad([](AlignConfig& c) { c.position_tolerance = -0.1; });
  bad([](AlignConfig& c) { c.position_tolerance = 0.0; });
  bad([](AlignConfig& c) { c.position_tolerance = std::nan(""); });
  bad([](AlignConfig& c) { c.angle_tolerance = -1.0; });
  bad([](AlignConfig& c) { c.angle_tolerance = 2.0; });
  bad([](AlignConfig& c) { c.radius_tolerance = -0.01; });
  bad([](AlignConfig& c) { c.min_crossing_angle = 0.0; });
  bad([](AlignConfig& c) { c.max_pair_distance = 0.0; });
  bad([](AlignConfig& c) { c.min_matches = 1; });
  bad([](AlignConfig& c) { c.delta = -1; });
  bad([](AlignConfig& c) { c.cluster_x = -0.1; });
  bad([](AlignConfig& c) { c.cluster_y = INFINITY; });
  bad([](AlignConfig& c) { c.cluster_theta = -0.1; });
  bad([](AlignConfig& c) { c.max_solutions = 0; });
  bad([](AlignConfig& c) { c.loss_scale = -1.0; });
  bad([](AlignConfig& c) { c.deadline_ms = -5.0; });
  bad([](AlignConfig& c) { c.spare_features = -2; });
  EXPECT_NO_THROW(align(map, map, AlignConfig{}));
}

TEST(Align, EmptyOrDegenerateMapsThrowInputError) {
  FeatureMap empty, map;
  add(map, Target::corner({0, 0}));
  EXPECT_THROW(align(empty, map), InputError);
  EXPECT_THROW(align(map, empty), InputError);
  FeatureMap degenerate;
  add(degenerate, Target::plane({1, 1}, {1, 1}));
  EXPECT_THROW(align(map, degenerate), InputError);
}

TEST(Align, TooFewFeaturesGiveNoSolutionRatherThanAnError) {
  FeatureMap map;
  add(map, Target::corner({0, 0}));
  const RelocationResult result = align(map, map);
  EXPECT_TRUE(result.solutions.empty());
  EXPECT_TRUE(result.complete);
}

}  // namespace
}  // namespace echoloc
