// Whole-drive tracking (pipeline/track.h): on seeded random drives through shipped
// environments the right place locks early and stays locked; a kidnapped robot's lock ends
// and a new one forms where it was put; a real drive's floors; bad logs.
#include "pipeline/track.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "data/rings.h"
#include "data/trajectory.h"
#include "evaluation/track_score.h"
#include "geometry/errors.h"
#include "maps/free_space.h"
#include "support/datasets.h"

namespace echoloc {
namespace {

const std::string kRoot = ECHOLOC_SOURCE_DIR;

std::vector<Eigen::Vector2d> shipped_path(const std::string& env) {
  std::ifstream in(kRoot + "/data/datasets/" + env + "-path.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  std::vector<Eigen::Vector2d> path;
  for (const auto& p : j) path.emplace_back(p[0].get<double>(), p[1].get<double>());
  return path;
}

// A new drive along a shipped environment's path: the realistic sonar and drifting odometry of
// scripts/make-datasets.sh, seeded.
SonarLog random_drive(const FeatureMap& map, const std::string& env, unsigned seed) {
  std::mt19937_64 rng(seed);
  return simulate_trajectory(make_scene(map), ring_b21(), drive_path(shipped_path(env)), SimulatorConfig::realistic(),
                             OdometryConfig{}, rng);
}

TrackScore tracked(const FeatureMap& map, const SonarLog& log, const RelocationConfig& config, int first = 0,
                   int last = -1, const TrackConfig& track_config = {}) {
  const SegmentRelocator relocator(map, config);
  if (last < 0) last = static_cast<int>(log.frames.size()) - 1;
  return score_track(track(relocator, log, first, last, track_config), log, 0.0);
}

RelocationConfig for_log(const SonarLog& log) {
  RelocationConfig config;
  config.min_range = log.min_range;
  config.max_range = log.max_range;
  config.threads = 1;
  return config;
}

struct DriveCase {
  std::string env;
  unsigned seed;
  int first;  // where the drive starts: the robot is lost there
};
std::string case_name(const ::testing::TestParamInfo<DriveCase>& info) {
  return info.param.env + "_seed" + std::to_string(info.param.seed) + "_from" + std::to_string(info.param.first);
}

class SeededDrives : public ::testing::TestWithParam<DriveCase> {};

TEST_P(SeededDrives, TheRightPlaceLocksWithinThreeMetresAndStaysLocked) {
  const DriveCase c = GetParam();
  const testing::Dataset d = testing::shipped_dataset(c.env, "drive");
  const SonarLog log = random_drive(d.map, c.env, c.seed);
  RelocationConfig config = d.config;
  config.threads = 1;
  const TrackScore s = tracked(d.map, log, config, c.first);
  EXPECT_EQ(s.false_locks, 0);
  EXPECT_GE(s.coverage, 0.99);
  EXPECT_GE(s.within_tight, 0.99);
  ASSERT_GE(s.online_first_lock, 0);
  EXPECT_LE(s.metres_before_online_lock, 3.0);
}

INSTANTIATE_TEST_SUITE_P(Environments, SeededDrives,
                         ::testing::Values(DriveCase{"building1", 101, 0}, DriveCase{"building1", 102, 120},
                                           DriveCase{"building5", 103, 0}, DriveCase{"building5", 104, 200},
                                           DriveCase{"museum", 105, 0}),
                         case_name);

// A locked frame's sigma is its uncertainty in the map frame: never below the map's own error,
// however many returns matched the same walls (pipeline/track.cc, in_the_map).
TEST(Track, ALockedFramesSigmaIncludesTheMapsOwnError) {
  const testing::Dataset d = testing::shipped_dataset("building1", "drive");
  const SegmentRelocator relocator(d.map, d.config);
  const TrackConfig config;
  const TrackResult r = track(relocator, random_drive(d.map, "building1", 11), 0, 80, config);
  int locked = 0;
  for (const TrackFrame& f : r.frames) {
    if (f.status != TrackStatus::Locked) continue;
    ++locked;
    ASSERT_TRUE(f.sigma.has_value());
    EXPECT_GE(f.sigma->x(), config.beam.map_sigma) << "frame " << f.frame;
    EXPECT_GE(f.sigma->y(), config.beam.map_sigma) << "frame " << f.frame;
  }
  EXPECT_GT(locked, 60);
}

// A map made of the west of building1 only (its walls and its free space end at a line the
// drive crosses, as a SLAM map of a building half seen, the rest unknown): east of the line the
// hypothesis goes on by odometry, neither confirmed nor refuted by the map, so no frame there is
// locked (without the map's free space its look-alikes 7 m back lock 26 of 160 frames wrong); west
// of it the drive locks, on the map's ground.
TEST(Track, GroundTheMapNeverSawIsNeverLocked) {
  testing::Dataset d = testing::shipped_dataset("building1", "drive");
  const SonarLog log = random_drive(d.map, "building1", 11);
  const int last = std::min<int>(160, static_cast<int>(log.frames.size()) - 1);  // 24 m of it
  std::vector<double> xs;
  for (int k = 0; k <= last; ++k) xs.push_back(log.frames[k].truth->x);
  std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
  const double cut = xs[xs.size() / 2];
  const Eigen::AlignedBox2d box = make_scene(d.map).bounds();
  const FreeGrid grid = free_grid(d.map, box, 0.1, 0.0, walls_closed(d.map));
  // Free where the robot can be, occupied (walls and outside) elsewhere west of the line, unknown east of it.
  std::vector<GroundCell> cells(grid.free.size());
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t k = std::size_t(j) * grid.nx + i;
      cells[k] = grid.centre(i, j).x() > cut ? GroundCell::Unknown : grid.free[k] ? GroundCell::Free : GroundCell::Occupied;
    }
  FeatureMap west{d.map.name, {}, Ground(Pose2{grid.origin.x(), grid.origin.y(), 0.0}, grid.cell, grid.nx, grid.ny, cells)};
  for (const Feature& f : d.map.features)
    if (f.target.a.x() <= cut && (f.target.type != TargetType::Plane || f.target.b.x() <= cut)) west.features.push_back(f);
  RelocationConfig config = d.config;
  config.threads = 1;
  const SegmentRelocator relocator(west, config);
  const TrackResult r = track(relocator, log, 0, last, TrackConfig{});
  const Ground ground = west.free_space.grown(kGroundMargin);
  int west_frames = 0, west_locked = 0, east_frames = 0, east_locked = 0;
  for (const TrackFrame& f : r.frames) {
    const double x = log.frames[f.frame].truth->x;
    const bool locked = f.status == TrackStatus::Locked;
    if (x < cut - 2.0) west_frames += 1, west_locked += locked;
    if (x > cut + 2.0) east_frames += 1, east_locked += locked;
    if (locked) {
      EXPECT_TRUE(ground.holds(f.pose->translation())) << "frame " << f.frame;
    }
  }
  EXPECT_GT(east_frames, 20);
  EXPECT_GT(west_locked, west_frames / 2);
  EXPECT_EQ(score_track(r, log, 0.0).false_locks, 0) << east_locked << " of " << east_frames << " east frames locked";
}

TEST(Track, AKidnappedRobotsLockEndsAndANewOneFormsWhereItWasPut) {
  const testing::Dataset d = testing::shipped_dataset("building5", "drive");
  const SonarLog drive = random_drive(d.map, "building5", 7);
  // Frames 0-149, then frames 260-409 with odometry that never saw the jump.
  SonarLog log = drive;
  log.frames.assign(drive.frames.begin(), drive.frames.begin() + 150);
  const Pose2 join = drive.frames[149].odom.compose(drive.frames[259].odom.inverse());
  for (int k = 260; k < 410 && k < static_cast<int>(drive.frames.size()); ++k) {
    Frame f = drive.frames[k];
    f.odom = join.compose(f.odom);
    f.t = log.frames.back().t + 0.5;
    log.frames.push_back(f);
  }
  RelocationConfig config = d.config;
  config.threads = 1;
  const SegmentRelocator relocator(d.map, config);
  const TrackResult r = track(relocator, log, 0, static_cast<int>(log.frames.size()) - 1, TrackConfig{});
  const auto error = [&](const TrackFrame& f) {
    const Pose2& t = *log.frames[f.frame].truth;
    return std::hypot(f.pose->x - t.x, f.pose->y - t.y);
  };
  int wrong_locks = 0, relocked_at = -1;
  for (int k = 150; k < static_cast<int>(r.frames.size()); ++k) {
    const TrackFrame& f = r.frames[k];
    if (f.status != TrackStatus::Locked) continue;
    if (error(f) > 1.0) ++wrong_locks;
    if (error(f) <= 0.25 && relocked_at < 0) relocked_at = k;
  }
  EXPECT_LE(wrong_locks, 5) << "the old lock must end within a few frames of the jump";
  ASSERT_GE(relocked_at, 0) << "no new lock at the new place";
  EXPECT_LE(relocked_at, 150 + 60);
  const TrackScore s = score_track(r, log, 0.0);
  EXPECT_GE(s.within_loose, 0.95);
}

TEST(Track, TheRealIntelDriveLocksEverywhereWithoutAFalseLock) {
  const FeatureMap map = read_map(kRoot + "/maps/real/intel_real.json");
  const SonarLog log = read_log(kRoot + "/data/real/intel-sonar.json");
  const TrackScore s = tracked(map, log, for_log(log));
  EXPECT_EQ(s.false_locks, 0);
  EXPECT_GE(s.coverage, 0.95);
  EXPECT_GE(s.within_loose, 0.95);
  EXPECT_LE(s.metres_before_online_lock, 30.0);
}

// The end of the real CSAIL drive: a lock is carried into a room where its heading slides 10 deg
// while its covariance says 1. Its returns then fit less than the right place's would, the wide
// twin and the search that this calls for find the right place, and the slid lock ends before it
// is false.
TEST(Track, ALockThatSlidOnARealDriveEndsBeforeItIsFalse) {
  const FeatureMap map = read_map(kRoot + "/maps/real/csail_real.json");
  const SonarLog log = read_log(kRoot + "/data/real/csail-sonar.json");
  const int last = static_cast<int>(log.frames.size()) - 1;
  const TrackScore s = tracked(map, log, for_log(log), last - 75, last);
  std::printf("[ measured ] CSAIL frames %d-%d: coverage %.3f, within 0.25 m / 10 deg %.3f, %d false locks\n",
              last - 75, last, s.coverage, s.within_loose, s.false_locks);
  EXPECT_EQ(s.false_locks, 0);
  // Not a refusal to lock: measured 0.72 (after the slide the place stays ambiguous until a
  // search confirms it again).
  EXPECT_GE(s.coverage, 0.6);
}

TEST(Track, ALogWithoutOdometryOrReturnsNeverLocks) {
  const testing::Dataset d = testing::shipped_dataset("building1", "drive");
  SonarLog still = d.log;
  still.frames.resize(40);
  for (Frame& f : still.frames) {
    f.odom = {};
    for (auto& r : f.ranges) r.reset();
  }
  const SegmentRelocator relocator(d.map, d.config);
  const TrackResult r = track(relocator, still, 0, 39, TrackConfig{});
  ASSERT_EQ(r.frames.size(), 40u);
  for (const TrackFrame& f : r.frames) EXPECT_NE(f.status, TrackStatus::Locked) << "frame " << f.frame;
}

TEST(Track, AFrameRangeOutsideTheLogIsRefused) {
  const testing::Dataset d = testing::shipped_dataset("building1", "drive");
  const SegmentRelocator relocator(d.map, d.config);
  EXPECT_THROW(track(relocator, d.log, 5, 3, TrackConfig{}), InputError);
  EXPECT_THROW(track(relocator, d.log, 0, static_cast<int>(d.log.frames.size()), TrackConfig{}), InputError);
  TrackConfig bad;
  bad.unlock_margin = 2.0 * bad.lock_margin;
  EXPECT_THROW(track(relocator, d.log, 0, 10, bad), ConfigError);
}

}  // namespace
}  // namespace echoloc
