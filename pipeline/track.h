#pragma once
// Whole-drive relocation: many hypotheses carried along the odometry, offline.
//
//   for each frame k:
//     hypotheses = predict(hypotheses, odometry k-1 -> k)     // relocation/tracking.h
//     for each hypothesis h:                                  // steps 3-4 around h's pose:
//       h.score += update(h, returns of k).log_likelihood     //   match, score, refine
//                                                             // (on a map with free space:
//                                                             //   through a wall, h goes; on
//                                                             //   unknown ground, h is carried
//                                                             //   by odometry, scored as the best)
//     merge(hypotheses); prune(hypotheses)                    // agreeing ones merge; weak and
//                                                             //   inconsistent ones go
//     if locked and the best fits less than the right place would (at most once a window):
//       hypotheses += the best's wide twin                    // re-tracked over the window from a seed's spread
//     if that, or not locked and (the best explains too little, or W frames since the last search):
//       hypotheses += segment_relocation(frames k-W+1..k)     // the search: pipeline/segment_relocation.h
//     status k = locked     if the best leads every rival by lock_margin, explains its frames
//                           and stands on the map's ground
//                ambiguous  if hypotheses remain
//                lost       otherwise
//   smooth: every stretch of locked frames takes its hypothesis's RTS-smoothed history, and
//   before the stretch the hypothesis is tracked back from the lock along the odometry (the same
//   update, frames in reverse) as far as its returns fit as the right place's would; a frame is
//   locked where all the locks that reach it agree, ambiguous where they do not.
//
// A hypothesis's score is its log-likelihood (the beam model of relocation/tracking.h) summed
// over the frames it was carried through; one born later starts birth_penalty below the best,
// so it must out-explain the incumbent by that much before it leads. Scores differ only by the
// returns the hypotheses explain differently, so a look-alike place falls behind at the first
// door, corner or pillar the right place explains and it does not. The thresholds and the
// measurements that set them: docs/track.md.
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "data/odometry.h"
#include "data/sonar_log.h"
#include "pipeline/segment_relocation.h"
#include "relocation/tracking.h"

namespace echoloc {

struct TrackConfig {
  BeamModel beam;                             // the sonar (range limits from the log)
  OdometryConfig odometry;                    // how the log's odometry drifts (data/odometry.h defaults)
  int window = 10;                            // frames of the segments whose relocation seeds hypotheses
  int seed_solutions = 8;                     // hypotheses taken from one search (its best first)
  Eigen::Vector3d seed_sigma{0.5, 0.5, 0.1};  // a seeded pose's 1-sigma (m, m, rad): segment poses are
                                              // compromises over their odometry
  double lock_margin = 12.0;                  // nats: the best must lead every rival by this to lock
  double unlock_margin = 6.0;                 // nats: a lock holds while the lead stays above this
  double birth_penalty = 6.0;                 // nats: a hypothesis born later starts this far below the best
  double prune_margin = 25.0;                 // nats: hypotheses this far behind the best are dropped
  // A hypothesis whose last fit_frames frames explain fit_margin nats less than "all clutter"
  // would cannot lock and calls for a search; at twice that it is dropped (kidnapped, diverged).
  // At the true poses of the real logs, 6 frames fall below -6.5 nats in one window in 1941
  // (docs/track.md).
  double fit_margin = 8.0;
  int fit_frames = 6;
  // A locked hypothesis whose last fit_frames frames explain their returns this many standard
  // deviations less than the beam model expects of the right place (FrameUpdate::expected_fit)
  // calls for rivals (at most once a window): its wide twin (its belief a window back with
  // seed_sigma, tracked again) and a search. A rival that out-explains it ends a lock that slid.
  // At the true poses of the real logs 0-5 % of 6-frame windows fall 2 deviations short (a false
  // alarm costs one search), and a lock that has slid 0.5 m / 10 deg on CSAIL 1-4 (docs/track.md).
  double search_shortfall = 2.0;
  // A frame is locked only where its pose is this sure (1-sigma of position along its worst
  // axis, m; of heading, rad): three of them inside the bound past which a lock is false
  // (1 m, 10 deg). Over ground the map does not cover, the odometry alone soon exceeds it.
  Eigen::Vector2d lock_sigma{1.0 / 3.0, 10.0 * 3.14159265358979323846 / 180.0 / 3.0};
  double merge_xy = 0.5;  // metres and radians: hypotheses closer than both merge
  double merge_theta = 0.15;
  int max_hypotheses = 24;  // the weakest beyond these are dropped

  // Whether a pose with this covariance of (x, y, theta) is sure enough to lock: its worst
  // position axis and its heading within lock_sigma.
  bool sure(const Eigen::Matrix3d& cov) const;
  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

enum class TrackStatus { Locked, Ambiguous, Lost };
const char* to_string(TrackStatus s);

// One frame of a tracked drive (../FORMATS.md, Track).
struct TrackFrame {
  int frame = 0;
  double t = 0;
  TrackStatus status = TrackStatus::Lost;
  std::optional<Pose2> pose;             // none when lost
  std::optional<Eigen::Vector3d> sigma;  // 1-sigma of x, y, theta for locked frames
  int hypotheses = 0;                    // places still considered at that frame
};

struct TrackStats {
  int searches = 0;            // seeding segment relocations
  double search_cpu_ms = 0;    // their CPU time (the process's, all threads)
  int online_first_lock = -1;  // the first frame the forward pass locked (-1: never)
  long long updates = 0;       // hypothesis-frame updates, forward and backward
};

struct TrackResult {
  std::vector<TrackFrame> frames;  // first..last, in order
  TrackStats stats;
};

// Called after each forward frame: frames done and in all (progress reports).
using TrackObserver = std::function<void(int done, int total)>;

// Tracks frames first..last of the log (range limits of the config's beam model replaced by
// the log's). The relocator seeds hypotheses; its map is the one tracked against. Throws
// InputError for a bad frame range, ConfigError for a bad config.
TrackResult track(const SegmentRelocator& relocator, const SonarLog& log, int first, int last,
                  const TrackConfig& config, const TrackObserver& observer = {});

}  // namespace echoloc
