#pragma once
// A tracked drive (pipeline/track.h) scored against the log's truth, by the yardstick of
// `echoloc evaluate --track`: how much of the drive is locked once a lock first forms, how
// accurate the locked frames are, how many are false locks, and how far the robot drove first.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "data/sonar_log.h"
#include "pipeline/track.h"

namespace echoloc {

struct TrackScoreConfig {
  double tight_xy = 0.10, tight_theta = 5.0 * 3.14159265358979323846 / 180.0;  // the segments' success
  double loose_xy = 0.25, loose_theta = 10.0 * 3.14159265358979323846 / 180.0;
  double false_xy = 1.0, false_theta = 10.0 * 3.14159265358979323846 / 180.0;  // a locked frame this far off is false
};

struct TrackScore {
  int frames = 0, locked = 0, ambiguous = 0, lost = 0;
  int first_lock = -1;                        // the first locked frame of the output (-1: none)
  int online_first_lock = -1;                 // the first frame the forward pass locked, before smoothing
  double coverage = 0;                        // locked share of the frames from first_lock on
  double within_tight = 0, within_loose = 0;  // shares of the locked frames
  int false_locks = 0;
  double metres_before_lock = 0;                               // odometry path before first_lock (truth path)
  double metres_before_online_lock = 0;                        // ... before online_first_lock
  double median_position_error = 0, median_heading_error = 0;  // locked frames
  double cpu_ms = 0;                                           // the whole drive
  int searches = 0;
};

// Throws InputError if a frame lacks truth.
TrackScore score_track(const TrackResult& result, const SonarLog& log, double cpu_ms,
                       const TrackScoreConfig& config = {});

std::string track_table(const std::string& title, const TrackScore& s);
nlohmann::json track_json(const TrackScore& s);

}  // namespace echoloc
