#pragma once
// What was sensed: the sensor ring, frames of ranges with odometry (and truth, for evaluation
// only), as the `echoloc-log/1` JSON of ../FORMATS.md. Readers validate and throw InputError
// naming the source, the frame index and the problem.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/pose2.h"

namespace echoloc {

struct Frame {
  double t = 0.0;
  Pose2 odom;                                 // pose by odometry, in the odometry frame
  std::vector<std::optional<double>> ranges;  // one per sensor; nullopt = no echo
  std::optional<Pose2> truth;                 // never read by relocation
};

struct SonarLog {
  std::vector<Pose2> sensors;  // each transducer's pose in the robot frame
  double min_range = 0.0;
  double max_range = 10.0;
  std::vector<Frame> frames;
};

struct LogLimits {
  // Read whole and parsed as a DOM, which costs about 9 bytes per byte of text (a 60 MB log of
  // 24 sonars peaks at 540 MB), so a larger file is refused before reading. 64 MiB holds 250,000
  // frames of 24 sonars: 7 hours at 10 Hz.
  std::size_t max_bytes = 64u << 20;
  std::size_t max_sensors = 1024;
  std::size_t max_frames = 10000000;
  double max_range_limit = 1000.0;  // metres: a larger max_range is rejected as absurd
  double max_coordinate = 1.0e6;    // metres: |x| and |y| of sensor mounts, odom and truth
};

SonarLog parse_log(std::string_view text, const std::string& source, const LogLimits& limits = {});
SonarLog read_log(const std::string& path, const LogLimits& limits = {});
std::string to_json(const SonarLog& log);
void write_log(const SonarLog& log, const std::string& path);

}  // namespace echoloc
