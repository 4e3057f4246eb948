#include "data/observations.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "geometry/errors.h"

namespace echoloc {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;
constexpr double kTol = 1e-12;

// Two sensors: one looking forward 0.2 m ahead, one looking left 0.2 m to the left.
// Odometry: start at the origin, drive 1 m along x, then turn left and drive 1 m along y.
SonarLog three_frame_log() {
  SonarLog log;
  log.sensors = {{0.2, 0.0, 0.0}, {0.0, 0.2, kHalfPi}};
  log.max_range = 10.0;
  log.frames.resize(3);
  log.frames[0] = {0.0, {0.0, 0.0, 0.0}, {3.8, 2.8}, std::nullopt};
  log.frames[1] = {0.5, {1.0, 0.0, 0.0}, {std::nullopt, 2.7}, std::nullopt};
  log.frames[2] = {1.0, {1.0, 1.0, kHalfPi}, {1.3, std::nullopt}, std::nullopt};
  return log;
}

void expect_observation(const Observation& o, int frame, int sensor, double x, double y, double theta, double range,
                        double travelled) {
  SCOPED_TRACE("frame " + std::to_string(frame) + " sensor " + std::to_string(sensor));
  EXPECT_EQ(o.frame, frame);
  EXPECT_EQ(o.sensor_index, sensor);
  EXPECT_NEAR(o.sensor.x, x, kTol);
  EXPECT_NEAR(o.sensor.y, y, kTol);
  EXPECT_NEAR(std::remainder(o.sensor.theta - theta, 2 * std::numbers::pi), 0.0, kTol);
  EXPECT_EQ(o.range, range);
  EXPECT_NEAR(o.travelled, travelled, kTol);
}

TEST(Observations, CarriesEverySensorIntoTheLastRobotFrame) {
  const auto obs = observations(three_frame_log(), 0, 2);
  ASSERT_EQ(obs.size(), 4u);  // no-echo ranges are skipped
  // In the last robot frame (at (1, 1) facing +y), a point (px, py) of the odometry frame is at
  // (py - 1, 1 - px), and headings turn by -pi/2. Robot at frame 0: (-1, 1, -pi/2).
  expect_observation(obs[0], 0, 0, -1.0, 0.8, -kHalfPi, 3.8, 2.0);  // mount (0.2, 0) -> (0, -0.2)
  expect_observation(obs[1], 0, 1, -0.8, 1.0, 0.0, 2.8, 2.0);       // mount (0, 0.2) -> (0.2, 0)
  // Robot at frame 1: (-1, 0, -pi/2).
  expect_observation(obs[2], 1, 1, -0.8, 0.0, 0.0, 2.7, 1.0);
  // Frame 2 is the reference: the sensor pose is its mount.
  expect_observation(obs[3], 2, 0, 0.2, 0.0, 0.0, 1.3, 0.0);
}

TEST(Observations, SubRangesUseTheirOwnLastFrame) {
  const SonarLog log = three_frame_log();
  const auto scan = observations(log, 1, 1);
  ASSERT_EQ(scan.size(), 1u);
  expect_observation(scan[0], 1, 1, 0.0, 0.2, kHalfPi, 2.7, 0.0);  // a single scan: the mount

  const auto first_two = observations(log, 0, 1);
  ASSERT_EQ(first_two.size(), 3u);
  // Last robot frame at (1, 0) facing +x: frame 0's robot is at (-1, 0, 0).
  expect_observation(first_two[0], 0, 0, -0.8, 0.0, 0.0, 3.8, 1.0);
  expect_observation(first_two[1], 0, 1, -1.0, 0.2, kHalfPi, 2.8, 1.0);
  expect_observation(first_two[2], 1, 1, 0.0, 0.2, kHalfPi, 2.7, 0.0);

  const auto last_two = observations(log, 1, 2);
  ASSERT_EQ(last_two.size(), 2u);
  expect_observation(last_two[0], 1, 1, -0.8, 0.0, 0.0, 2.7, 1.0);
  expect_observation(last_two[1], 2, 0, 0.2, 0.0, 0.0, 1.3, 0.0);
}

TEST(Observations, DependOnlyOnOdometryDifferences) {
  const SonarLog log = three_frame_log();
  SonarLog moved = log;
  const Pose2 offset{-7.5, 3.25, 2.0};
  for (Frame& f : moved.frames) f.odom = offset.compose(f.odom);
  const auto a = observations(log, 0, 2);
  const auto b = observations(moved, 0, 2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    expect_observation(b[i], a[i].frame, a[i].sensor_index, a[i].sensor.x, a[i].sensor.y, a[i].sensor.theta, a[i].range,
                       a[i].travelled);
  }
}

TEST(Observations, TravelledIsThePathLengthNotTheDisplacement) {
  SonarLog log;
  log.sensors = {{0.0, 0.0, 0.0}};
  log.frames = {{0.0, {0.0, 0.0, 0.0}, {1.0}, std::nullopt},
                {1.0, {3.0, 4.0, 1.0}, {1.0}, std::nullopt},   // 5 m
                {2.0, {3.0, 4.0, -2.0}, {1.0}, std::nullopt},  // turning on the spot: 0 m
                {3.0, {0.0, 0.0, 0.0}, {1.0}, std::nullopt}};  // 5 m back
  const auto obs = observations(log, 0, 3);
  ASSERT_EQ(obs.size(), 4u);
  EXPECT_NEAR(obs[0].travelled, 10.0, kTol);
  EXPECT_NEAR(obs[1].travelled, 5.0, kTol);
  EXPECT_NEAR(obs[2].travelled, 5.0, kTol);
  EXPECT_NEAR(obs[3].travelled, 0.0, kTol);
  // Frame 0 and frame 3 are at the same odometry pose.
  EXPECT_NEAR(obs[0].sensor.x, 0.0, kTol);
  EXPECT_NEAR(obs[0].sensor.y, 0.0, kTol);
}

TEST(Observations, RejectsFramesOutOfRange) {
  const SonarLog log = three_frame_log();
  for (const auto& [first, last] : {std::pair{-1, 0}, {0, 3}, {2, 1}, {3, 3}, {-5, -1}}) {
    try {
      observations(log, first, last);
      ADD_FAILURE() << first << ":" << last << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "frames " + std::to_string(first) + ":" + std::to_string(last) + " out of range: log has 3 frames");
    }
  }
  EXPECT_THROW(observations(SonarLog{}, 0, 0), InputError);
}

TEST(Observations, RejectsAFrameWithTheWrongNumberOfRanges) {
  SonarLog log = three_frame_log();
  log.frames[1].ranges.pop_back();
  EXPECT_THROW(observations(log, 0, 2), InputError);
  EXPECT_NO_THROW(observations(log, 2, 2));
}

}  // namespace
}  // namespace echoloc
