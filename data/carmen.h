#pragma once
// CARMEN log files (the text logs of the Radish data sets), plain or gzip-compressed: laser
// scans with the pose they were taken at, and odometry. Readers validate and throw InputError,
// one line naming the source, the line number and the problem
// ("log.gz: line 1234: FLASER: expected 180 ranges, found 12").
//
// Messages read (fields are whitespace-separated tokens; in messages, "field k" is the k-th
// token of the line, the message name being field 1, as in awk):
//   FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
//     Old-style front laser. The angles are not in the message: start -pi/2 and CARMEN's guess
//     of the increment, 1 deg for n = 180 or 181, 0.5 deg for n = 360 or 361 (the CSAIL log's
//     361 beams: 0.5 deg, -90..+90 deg), pi / n otherwise. max_range is 80 m unless an earlier
//     `PARAM robot_front_laser_max <v>` says otherwise. pose = x y theta (the pose the scan was
//     taken at: SLAM-corrected in the Radish "corrected" logs), odom = odom_x odom_y odom_theta.
//     `PARAM robot_frontlaser_offset` is not applied: FLASER's pose is already the laser's.
//   ROBOTLASER0..9 laser_type start_angle fov angular_resolution max_range accuracy
//     remission_mode n r1..rn k rem1..remk laser_x laser_y laser_theta robot_x robot_y
//     robot_theta tv rv forward_safety_dist side_safety_dist turn_axis ipc_ts hostname logger_ts
//     pose = the laser pose (so the laser offset is honoured), odom = the robot pose.
//   ODOM x y theta tv rv accel ipc_timestamp hostname logger_timestamp
// Skipped and counted in skipped_lines: comment lines (#), PARAM (after reading the laser max),
// SYNC, NMEA, NEFF, TRUEPOS, RLASER (rear laser), and any unknown message type. RAWLASER1..4
// are skipped too: they carry no pose, and attaching the latest ODOM pose would silently mix an
// odometry-frame pose with scan timing it was not measured at. Blank lines are ignored and not
// counted.
//
// Time: t is the logger_timestamp if it is finite and sane (|t| < 4e9: the 4.29497e+09 of
// some Radish logs is a negative time wrapped through an unsigned 32-bit integer), else the
// ipc_timestamp if sane, else the previous t of the same stream (0 before any). Then t is
// clamped to be non-decreasing within each stream (scans; odometry), so broken or backwards
// clocks yield repeated times, never a negative step. The streams are clamped separately
// because the corrected Radish logs insert an ODOM after each FLASER whose time is junk
// (-49.8, 0, ...) and ODOM lines logged slightly out of order. Note: the infinite-corridor
// log's clock runs backwards from 0 and then wraps, so its scans all get t = -0.445999 and
// its odometry t = 0: that log has no usable time.
//
// Ranges are kept as written: readings >= max_range (e.g. 81.91 in the CSAIL log, where the
// PARAM says 50 m) mean "no return" by convention and are left for the caller to interpret.
// Every number (ranges, poses, config) must parse in full and be finite; timestamps must parse
// but may be non-finite (they then fall back as above).
#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "geometry/pose2.h"

namespace echoloc {

struct LaserScan {
  double t = 0.0;
  Pose2 pose;  // where the scan was taken (the laser pose; robot centre for FLASER)
  Pose2 odom;  // robot pose by odometry as logged (corrected poses in the Radish logs)
  double start_angle = 0.0, angular_resolution = 0.0, max_range = 0.0;  // radians, metres
  std::vector<double> ranges;  // beam i at start_angle + i * angular_resolution, laser frame
};

struct OdomReading {
  double t = 0.0;
  Pose2 pose;
};

struct CarmenLog {
  std::vector<LaserScan> scans;
  std::vector<OdomReading> odometry;
  std::size_t skipped_lines = 0;  // comments, PARAM, SYNC, NMEA, RAWLASER and unknown messages
};

struct CarmenLimits {
  std::size_t max_bytes = 512u << 20;  // of (decompressed) text
  std::size_t max_lines = 20000000;
};

// Reads a file, gzip-compressed or not (told by the gzip magic bytes, not the name), streaming:
// at most max_bytes of decompressed text are ever read. Errors name `path`.
CarmenLog read_carmen(const std::string& path, const CarmenLimits& limits = {});
// Parses plain CARMEN text from `in`; errors name `source`. A log without any laser scan
// (including an empty one) is an InputError "no laser scans".
CarmenLog parse_carmen(std::istream& in, const std::string& source, const CarmenLimits& limits = {});

}  // namespace echoloc
