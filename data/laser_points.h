#pragma once
// A laser scan (data/carmen.h) as the points of maps/scan_lines.h: beam i at angle
// start_angle + i * angular_resolution in the laser frame; a reading r in (min_range,
// min(max_range, scan.max_range)) is a point, any other reading (no return, the laser's "max
// range" convention, too near, too far to use) is a gap before the next point (or after the
// last one).
#include "data/carmen.h"
#include "maps/scan_lines.h"

namespace echoloc {

// The points in the frame where the laser is at `laser_pose` (scan.pose: the map frame; the
// identity: the laser's own frame), seen from the laser's position.
ScanPoints laser_points(const LaserScan& scan, const Pose2& laser_pose, double min_range, double max_range);

}  // namespace echoloc
