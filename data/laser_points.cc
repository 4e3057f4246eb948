#include "data/laser_points.h"

#include <algorithm>
#include <cmath>

namespace echoloc {

ScanPoints laser_points(const LaserScan& scan, const Pose2& laser_pose, double min_range, double max_range) {
  ScanPoints out;
  out.origins.push_back(laser_pose.translation());
  const double limit = std::min(max_range, scan.max_range);
  bool gap = false;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!(r > min_range && r < limit)) {
      gap = true;
      continue;
    }
    const double a = scan.start_angle + double(i) * scan.angular_resolution;
    out.points.push_back(laser_pose.transform({r * std::cos(a), r * std::sin(a)}));
    out.after_gap.push_back(gap);
    gap = false;
  }
  if (gap) out.after_gap.push_back(1);  // beams without a return follow the last point
  return out;
}

}  // namespace echoloc
