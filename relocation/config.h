#pragma once
// The one configuration of single-scan and multi-vantage relocation (Algorithm 1). Defaults
// are the thesis's control parameters (section 3.2, Algorithm 1 lines 8-14).
#include <numbers>

#include "data/odometry.h"

namespace echoloc {

enum class RobustLoss { None, Huber, Cauchy };

struct RelocationConfig {
  static constexpr double kDeg = std::numbers::pi / 180.0;

  double range_tolerance = 0.10;       // r_e, metres: |R_hat - R| <= r_e is a match (Eq. 3.3)
  double beta = 50.0 * kDeg;           // visibility angle, full width (Eq. 3.2)
  int min_matches = 6;                 // N: fewest matched returns for a solution
  int delta = 0;                       // Delta: keep solutions within Delta matches of the best
  double cluster_xy = 0.10;            // x_e = y_e, metres (step 5)
  double cluster_theta = 10.0 * kDeg;  // theta_e (step 5)
  double min_range = 0.0;              // metres; the CLI takes both limits from the log
  double max_range = 10.0;             // metres
  // The farthest apart two sensors of one frame may be (metres; a ring of radius 0.5 m: 1 m).
  // It bounds how far apart two targets of one generating pairing can be, which sizes the
  // per-map pairing index; relocate() throws InputError for a frame whose sensors are wider.
  double max_sensor_spacing = 1.0;

  // Step 4, least squares (relocation/refine.h). A range R weighs 1 / (range_sigma +
  // range_sigma_per_metre * R) (Polaroid sonar: about 1 cm plus 1 % of range, the speed of
  // sound drifting with temperature); each return's bearing off its sensor axis weighs
  // 1 / bearing_sigma, the spread of a bearing uniform over the 50 deg cone (50 / sqrt(12));
  // leaving a cone (Eq. 3.2) costs (excess angle / angle_sigma)^2. Measured on the realistic
  // simulator (50 museum scans), the range-growing sigma raised correct poses from 39 to 44.
  double range_sigma = 0.01;  // metres
  double range_sigma_per_metre = 0.01;
  double bearing_sigma = 14.43 * kDeg;
  double angle_sigma = 1.0 * kDeg;
  RobustLoss loss = RobustLoss::Huber;  // on range residuals, scale `loss_scale` (in sigmas)
  double loss_scale = 2.0;
  int refine_rounds = 3;  // re-match and re-solve until the matches stop changing

  // The odometry model that carried a segment's returns into its last frame (data/odometry.h;
  // the simulator's and the pseudo-sonar's). A return carried by L metres (its `travelled`)
  // is off by the offset odometry accumulated over L, of standard deviation
  // sigma_o = carried_sigma(odometry, L).position, so its range sigma in step 4 is
  // sqrt(sigma_R^2 + sigma_o^2), and a trajectory's first matching gates it by
  // sqrt(r_e^2 + (3 sigma_o)^2) (relocation/trajectory.h; docs/segments.md). A single scan's
  // returns carry none.
  OdometryConfig odometry;

  // Off by default: a feature may explain returns of several sensors (three adjacent sonars
  // hear the same wall); each return still matches at most one feature. When true, each feature
  // also explains at most one return.
  bool unique_features = false;

  int max_solutions = 0;     // 0: return every cluster
  double deadline_ms = 0.0;  // 0: no deadline; else stop searching and mark incomplete
  // Threads for the parts of a relocation that split into independent work: the tree's target
  // faces for each pair of returns (maps of 256 faces or more; see Relocator::relocate) and the
  // trial poses a segment verifies (Relocator::verify). The result is identical for any count.
  // 0: all cores. >= 0.
  int threads = 0;

  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

}  // namespace echoloc
