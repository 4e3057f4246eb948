// Bounded search (RelocationConfig::deadline_ms, issue 6): on adversarial inputs (5000 random
// walls, 48 sonars, every range equal, a map of parallel walls) relocate() returns within the
// deadline plus a margin, and a result cut short is marked incomplete only once the deadline has
// passed, with well-formed solutions. The margin is generous (noisy machines, sanitizer builds):
// a 300 ms deadline must return within 1.3 s. The time and memory counted include building the
// Relocator: its per-map index grows as the search needs it, inside the deadline.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "data/rings.h"
#include "data/simulator.h"
#include "relocation/relocate.h"
#include "support/adversarial.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

constexpr double kDeadlineMs = 300.0;
constexpr double kMarginMs = 1000.0;

RelocationConfig bounded() {
  RelocationConfig c;
  c.deadline_ms = kDeadlineMs;
  return c;
}

// The scene of each adversarial map, made once for all tests.
const Scene& scene(const std::string& name) {
  static std::map<std::string, Scene> made;
  auto it = made.find(name);
  if (it == made.end()) {
    const FeatureMap map = name == "random walls"     ? testing::random_walls(5000)
                           : name == "parallel walls" ? testing::parallel_walls()
                                                      : testing::corridor(60.0).map;
    it = made.emplace(name, make_scene(map)).first;
  }
  return it->second;
}

long max_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

long rss_kb() {
  long pages = 0, resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

// A Relocator built and relocate() run within the deadline plus the margin; an incomplete
// result means the deadline passed; solutions are well-formed; memory stays bounded.
void expect_bounded(const std::string& map, const std::vector<Observation>& obs) {
  // The peak over the memory in use before: the search's own peak if it sets a new high.
  const long rss_before = rss_kb();
  const auto started = std::chrono::steady_clock::now();
  const Relocator r(scene(map), bounded());
  const RelocationResult result = r.relocate(obs);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  const double grown_mb = std::max(0L, max_rss_kb() - rss_before) / 1024.0;
  ::testing::Test::RecordProperty("elapsed_ms", std::to_string(ms));
  ::testing::Test::RecordProperty("complete", result.complete ? "true" : "false");
  std::printf("[ measured ] %zu returns: %.1f ms (deadline %.0f ms), complete %s, %zu solutions, peak RSS +%.1f MB\n",
              obs.size(), ms, kDeadlineMs, result.complete ? "yes" : "no", result.solutions.size(), grown_mb);
  EXPECT_LE(ms, kDeadlineMs + kMarginMs) << "the deadline did not bound the search";
  if (!result.complete) {
    EXPECT_GE(ms, kDeadlineMs) << "marked incomplete before the deadline";
  }
  EXPECT_LE(grown_mb, 256.0) << "the search's memory grew without bound";
  for (const Solution& s : result.solutions) {
    EXPECT_TRUE(std::isfinite(s.pose.x) && std::isfinite(s.pose.y) && std::isfinite(s.pose.theta));
    EXPECT_GE(s.matches, r.config().min_matches);
    EXPECT_EQ(s.matches, static_cast<int>(s.assignment.size()));
  }
}

const std::vector<Pose2> kRing48 = uniform_ring(48, 0.3);

TEST(Deadline, FiveThousandWallsRandomRanges) {
  expect_bounded("random walls", testing::random_ranges(ring_b21(), 0.5, 8.0, 1));
}

TEST(Deadline, FiveThousandWalls48SonarsEveryRangeEqual) {
  expect_bounded("random walls", testing::equal_ranges(kRing48, 2.0));
}

TEST(Deadline, ParallelWalls48SonarsEveryRangeEqual) {
  expect_bounded("parallel walls", testing::equal_ranges(kRing48, 1.0));
}

TEST(Deadline, ParallelWallsSimulatedScan) {
  expect_bounded("parallel walls", testing::simulated_scan(testing::parallel_walls(), kRing48, 2));
}

// Five frames of 48 equal returns, as a segment standing still.
TEST(Deadline, ParallelWallsSegmentOfEqualScans) {
  std::vector<Observation> obs;
  for (int frame = 0; frame < 5; ++frame)
    for (Observation o : testing::equal_ranges(kRing48, 1.0)) {
      o.frame = frame;
      obs.push_back(o);
    }
  expect_bounded("parallel walls", obs);
}

TEST(Deadline, Corridor48SonarsEveryRangeEqual) { expect_bounded("corridor", testing::equal_ranges(kRing48, 1.1)); }

// A deadline that is not reached changes nothing: same solutions as without one.
TEST(Deadline, UnreachedDeadlineChangesNothing) {
  const testing::TestScene scene = testing::gallery();
  RelocationConfig generous;
  generous.deadline_ms = 60000.0;
  const Relocator with(make_scene(scene.map), generous), without(make_scene(scene.map), RelocationConfig{});
  std::mt19937_64 rng(3);
  const std::vector<Pose2> ring = ring_b21();
  const auto ranges =
      simulate_scan(make_scene(scene.map), ring, testing::random_pose(scene, rng), SimulatorConfig{}, rng);
  std::vector<Observation> obs;
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ranges[i]) obs.push_back({ring[i], *ranges[i], 0, static_cast<int>(i), 0.0});
  ASSERT_GE(obs.size(), 6u);
  const RelocationResult a = with.relocate(obs), b = without.relocate(obs);
  EXPECT_TRUE(a.complete);
  EXPECT_TRUE(b.complete);
  ASSERT_FALSE(b.solutions.empty());
  ASSERT_EQ(a.solutions.size(), b.solutions.size());
  for (std::size_t k = 0; k < a.solutions.size(); ++k) {
    EXPECT_EQ(a.solutions[k].matches, b.solutions[k].matches);
    EXPECT_DOUBLE_EQ(a.solutions[k].pose.x, b.solutions[k].pose.x);
    EXPECT_DOUBLE_EQ(a.solutions[k].pose.y, b.solutions[k].pose.y);
  }
}

}  // namespace
}  // namespace echoloc
