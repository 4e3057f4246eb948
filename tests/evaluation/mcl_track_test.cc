// Monte Carlo localization over a whole drive read as a tracked drive (evaluation/mcl_track.h):
// on seeded drives through an asymmetric room it locks on the truth and nowhere else, and
// watching every frame leaves the filter's own run unchanged.
#include "evaluation/mcl_track.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "evaluation/track_score.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

using testing::l_room_drive;

using testing::l_room_mcl_config;

class MclTrackDrives : public ::testing::TestWithParam<unsigned> {};

TEST_P(MclTrackDrives, LocksOnTheTruthAndNowhereElse) {
  const SonarLog log = l_room_drive(GetParam());
  ASSERT_GT(log.frames.size(), 40u);
  const MonteCarloLocalizer mcl(testing::l_room().map, l_room_mcl_config(log));
  const TrackResult r = track_with_mcl(mcl, log, 0, 39);
  ASSERT_EQ(r.frames.size(), 40u);
  EXPECT_EQ(r.frames.front().frame, 0);
  const TrackFrame& last = r.frames.back();
  ASSERT_EQ(last.status, TrackStatus::Locked);
  const Pose2 truth = *log.frames[39].truth;
  EXPECT_LT(std::hypot(last.pose->x - truth.x, last.pose->y - truth.y), 0.2);
  EXPECT_LT(std::abs(wrap_angle(last.pose->theta - truth.theta)), 5.0 * std::numbers::pi / 180.0);
  const TrackScore s = score_track(r, log, 0.0);
  EXPECT_EQ(s.first_lock, r.stats.online_first_lock) << "no smoothing: the online lock is the answer's";
  EXPECT_EQ(s.false_locks, 0);
  EXPECT_GT(s.within_loose, 0.9);
  for (const TrackFrame& f : r.frames) {
    if (f.status == TrackStatus::Locked) {
      EXPECT_TRUE(f.sigma.has_value()) << "frame " << f.frame;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, MclTrackDrives, ::testing::Values(21u, 22u, 23u));

TEST(MclTrack, WatchingEveryFrameLeavesTheFiltersRunUnchanged) {
  const SonarLog log = l_room_drive(21);
  MclConfig c = l_room_mcl_config(log);
  c.particles = 5000;
  const MonteCarloLocalizer mcl(testing::l_room().map, c);
  const MclResult alone = mcl.localize(log, 3, 25);
  int seen = 0;
  const MclResult watched =
      mcl.localize(log, 3, 25, [&](int frame, std::span<const Pose2> x, std::span<const double> w) {
        EXPECT_EQ(frame, 3 + seen++);
        EXPECT_EQ(x.size(), w.size());
      });
  EXPECT_EQ(seen, 23);
  ASSERT_EQ(alone.result.solutions.size(), watched.result.solutions.size());
  for (std::size_t k = 0; k < alone.result.solutions.size(); ++k) {
    EXPECT_EQ(alone.result.solutions[k].pose.x, watched.result.solutions[k].pose.x);
    EXPECT_EQ(alone.result.solutions[k].cluster_size, watched.result.solutions[k].cluster_size);
  }
}

}  // namespace
}  // namespace echoloc
