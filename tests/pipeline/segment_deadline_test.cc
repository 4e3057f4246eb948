// One deadline bounds a whole segment (RelocationConfig::deadline_ms through SegmentRelocator):
// the last frame's search and the search over every return share it, rather than each getting
// its own. Adversarial segments (parallel walls, every range equal) must come back within the
// deadline plus a margin as generous as the single-scan deadline tests' (noisy machines,
// sanitizer builds), marked incomplete only once it has passed.
#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "data/rings.h"
#include "pipeline/segment_relocation.h"
#include "support/adversarial.h"

namespace echoloc {
namespace {

constexpr double kDeadlineMs = 300.0;
constexpr double kMarginMs = 1000.0;

// `frames` frames of the 48-sonar ring with every range equal, the robot moving 0.1 m along
// the walls between them; the last frame hears only `last_returns` of its sonars, so its own
// search is quick and the search over every return is left with the work.
std::vector<Observation> standing_segment(int frames, int last_returns) {
  const std::vector<Pose2> ring = uniform_ring(48, 0.3);
  std::vector<Observation> obs;
  for (int frame = 0; frame < frames; ++frame) {
    const double back = 0.1 * (frames - 1 - frame);  // this frame's robot, in the last frame's
    int kept = 0;
    for (Observation o : testing::equal_ranges(ring, 1.0)) {
      if (frame == frames - 1 && kept++ >= last_returns) break;
      o.sensor = Pose2{o.sensor.x - back, o.sensor.y, o.sensor.theta};
      o.frame = frame;
      o.travelled = back;
      obs.push_back(o);
    }
  }
  return obs;
}

void expect_bounded(const std::vector<Observation>& obs) {
  RelocationConfig config;
  config.deadline_ms = kDeadlineMs;
  const SegmentRelocator relocator(testing::parallel_walls(), config);
  const auto started = std::chrono::steady_clock::now();
  const RelocationResult result = relocator.relocate(obs);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  std::printf("[ measured ] segment of %zu returns: %.1f ms (deadline %.0f ms), complete %s, %zu solutions\n",
              obs.size(), ms, kDeadlineMs, result.complete ? "yes" : "no", result.solutions.size());
  EXPECT_LE(ms, kDeadlineMs + kMarginMs) << "the deadline did not bound the segment";
  if (!result.complete) {
    EXPECT_GE(ms, kDeadlineMs) << "marked incomplete before the deadline";
  }
  for (const Solution& s : result.solutions) {
    EXPECT_TRUE(std::isfinite(s.pose.x) && std::isfinite(s.pose.y) && std::isfinite(s.pose.theta));
    EXPECT_EQ(s.matches, static_cast<int>(s.assignment.size()));
  }
}

TEST(SegmentDeadline, EqualRangesAlongParallelWalls) { expect_bounded(standing_segment(5, 48)); }

TEST(SegmentDeadline, AQuickLastFrameLeavesTheWholeTreeTheRest) { expect_bounded(standing_segment(8, 3)); }

}  // namespace
}  // namespace echoloc
