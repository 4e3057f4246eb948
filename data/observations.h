#pragma once
// An observation is one range with the pose of its sensor in a common frame (../DESIGN.md):
// the interpretation-tree search, refinement and clustering take observations and never ask
// where they came from, so single-scan and multi-vantage relocation are one algorithm.
#include <vector>

#include "data/sonar_log.h"
#include "geometry/pose2.h"

namespace echoloc {

struct Observation {
  Pose2 sensor;        // sensor pose in the robot frame at the segment's last frame
  double range = 0.0;  // measured range R
  int frame = 0;       // frame index in the log
  int sensor_index = 0;
  double travelled = 0.0;  // odometry path length from this frame to the last (0 for a scan)
};

// The echoes of frames first..last (inclusive), each sensor pose carried into the robot frame
// at `last` by odometry: T = odom_last^-1 * odom_k * mount. Throws InputError on a bad range
// of frames.
std::vector<Observation> observations(const SonarLog& log, int first, int last);

}  // namespace echoloc
