#include "data/observations.h"

#include <string>

#include "geometry/errors.h"

namespace echoloc {

std::vector<Observation> observations(const SonarLog& log, int first, int last) {
  const auto n = log.frames.size();
  if (first < 0 || first > last || static_cast<std::size_t>(last) >= n) {
    throw InputError("frames " + std::to_string(first) + ":" + std::to_string(last) + " out of range: log has " +
                     std::to_string(n) + " frames");
  }
  const auto count = static_cast<std::size_t>(last - first + 1);

  // travelled[k - first]: odometry path length from frame k to `last`.
  std::vector<double> travelled(count, 0.0);
  for (int k = last - 1; k >= first; --k) {
    const auto& here = log.frames[static_cast<std::size_t>(k)].odom;
    const auto& next = log.frames[static_cast<std::size_t>(k) + 1].odom;
    travelled[static_cast<std::size_t>(k - first)] =
        travelled[static_cast<std::size_t>(k - first) + 1] + (next.translation() - here.translation()).norm();
  }

  const Pose2 to_last = log.frames[static_cast<std::size_t>(last)].odom.inverse();
  std::vector<Observation> out;
  for (int k = first; k <= last; ++k) {
    const Frame& frame = log.frames[static_cast<std::size_t>(k)];
    if (frame.ranges.size() != log.sensors.size()) {
      throw InputError("frame " + std::to_string(k) + ": ranges has " + std::to_string(frame.ranges.size()) +
                       " entries, expected " + std::to_string(log.sensors.size()) + " (one per sensor)");
    }
    const Pose2 robot = to_last.compose(frame.odom);  // robot at k, in the robot frame at `last`
    for (std::size_t i = 0; i < frame.ranges.size(); ++i) {
      if (!frame.ranges[i]) continue;
      Observation o;
      o.sensor = robot.compose(log.sensors[i]);
      o.range = *frame.ranges[i];
      o.frame = k;
      o.sensor_index = static_cast<int>(i);
      o.travelled = travelled[static_cast<std::size_t>(k - first)];
      out.push_back(o);
    }
  }
  return out;
}

}  // namespace echoloc
