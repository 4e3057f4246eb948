// Relocator::verify (steps 3-5 of Algorithm 1 from given poses) on the shipped drives: a pose
// handed in near the truth must come back at the truth, explaining what the truth explains.
// Forty-frame windows carry hundreds of returns whose old frames hold odometry heading error,
// so the sonar cones of all their matches often admit no common heading (Eq. 3.2): re-matching
// after refinement must not then let the first few returns choose the heading.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "data/observations.h"
#include "geometry/errors.h"
#include "relocation/relocate.h"
#include "support/datasets.h"
#include "support/identical.h"

namespace echoloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Verify, APoseNearTheTruthOfAWindowComesBackToIt) {
  const testing::Dataset d = testing::shipped_dataset("building5", "drive");
  const Relocator relocator(make_scene(d.map), d.config);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> offset(-0.05, 0.05), turn(-0.5 * kDeg, 0.5 * kDeg);
  int windows = 0;
  // 214 is the window where re-matching with an unbounded heading interval lost the truth (a
  // pose 4 cm from it explaining 593 of 785 returns re-matched 62 and ended 2.7 m away).
  for (const int last : {214, 59, 139, 299, 379}) {
    const std::vector<Observation> obs = observations(d.log, last - 39, last);
    const Pose2 truth = *d.log.frames[last].truth;
    for (int trial = 0; trial < 3; ++trial) {
      const Pose2 start{truth.x + offset(rng), truth.y + offset(rng), truth.theta + turn(rng)};
      const RelocationResult r = relocator.verify(obs, std::span<const Pose2>(&start, 1), 5.0 * kDeg);
      ASSERT_FALSE(r.solutions.empty()) << "window ending at " << last;
      const Solution& s = r.solutions.front();
      EXPECT_LT(std::hypot(s.pose.x - truth.x, s.pose.y - truth.y), 0.05) << "window ending at " << last;
      EXPECT_LT(std::abs(wrap_angle(s.pose.theta - truth.theta)), 2.0 * kDeg) << "window ending at " << last;
      // The truth explains 77-88 % of a window's returns on the simulated drives.
      EXPECT_GT(s.matches, 0.6 * double(obs.size()))
          << "window ending at " << last << ": " << s.matches << " of " << obs.size();
      ++windows;
    }
  }
  EXPECT_EQ(windows, 15);
}

// A growing list of poses verified in steps (Relocator::Verified) gives what one call over the
// whole list gives, bit for bit, and each step does only its new poses' work.
TEST(Verify, AGrowingListVerifiedInStepsIsTheListVerifiedAtOnce) {
  const testing::Dataset d = testing::shipped_dataset("building5", "drive");
  const Relocator relocator(make_scene(d.map), d.config);
  const std::vector<Observation> obs = observations(d.log, 130, 139);
  const Pose2 truth = *d.log.frames[139].truth;
  const std::vector<Pose2> poses = {{truth.x + 3.0, truth.y, truth.theta},
                                    {truth.x + 0.04, truth.y - 0.03, truth.theta + 1.0 * kDeg},
                                    {truth.x, truth.y + 2.0, truth.theta + 0.5},
                                    {truth.x - 0.02, truth.y, truth.theta - 0.5 * kDeg}};
  const RelocationResult once = relocator.verify(obs, poses, 5.0 * kDeg);
  Relocator::Verified verified;
  const RelocationResult first = relocator.verify(obs, std::span(poses).first(2), 5.0 * kDeg, verified);
  const RelocationResult stepped = relocator.verify(obs, poses, 5.0 * kDeg, verified);
  EXPECT_EQ(first.stats.trial_poses, 2);
  EXPECT_EQ(stepped.stats.trial_poses, 2);
  EXPECT_GT(first.stats.refined, 0);
  EXPECT_EQ(first.stats.refined + stepped.stats.refined, once.stats.refined);
  RelocationResult same_work = stepped;
  same_work.stats.refined = once.stats.refined;  // compared above
  testing::expect_identical(same_work, once);
  ASSERT_FALSE(once.solutions.empty());
  EXPECT_LT(std::hypot(once.solutions[0].pose.x - truth.x, once.solutions[0].pose.y - truth.y), 0.1);
  EXPECT_THROW(relocator.verify(obs, std::span(poses).first(1), 5.0 * kDeg, verified), InputError);
}

}  // namespace
}  // namespace echoloc
