#pragma once
// Local feature maps fused from a trajectory segment (multi-vantage relocation; Cheng's thesis,
// future work; after Leonard and Durrant-Whyte's regions of constant depth).
//
// The returns of frames A..B, each with its sensor pose carried into the frame of B by
// odometry (data/observations.h), are fused into the targets that explain them:
//
//   rays       = returns as range circles in their sensor cones         (fusion.h)
//   hypotheses = common tangents and common points of pairs of rays      // 0-2 each
//                whose sensors are near (adjacent sonars, nearby frames)
//   votes      = rays near the pair that agree with each hypothesis
//   repeat, strongest hypothesis first (lazy greedy over the votes):
//     skip     = if either ray of its proposing pair is already explained (by a stronger one)
//     support  = all unassigned rays that agree with it
//     classify = fit plane and point models to the support; keep the one more rays agree
//                with (ties: the smaller rms); points seen from a wide arc also try a circle
//     accept   = if enough rays from views spread wide enough agree; assign them
//   unexplained = rays no feature accepted (multipath, crosstalk, people)
//
// Each feature carries its support and fit uncertainty. Planes are the segment spanned by the
// specular points of their rays (a local map sees part of a wall); point targets are written
// as corners, since one sonar cannot tell a concave corner from a convex edge.
#include <span>
#include <string>
#include <vector>

#include "data/observations.h"
#include "geometry/target.h"
#include "local_mapping/config.h"
#include "maps/feature_map.h"

namespace echoloc {

struct LocalFeature {
  Target target;                // in the robot frame at the segment's last frame
  std::vector<int> support;     // indices of the observations it explains
  double rms = 0.0;             // range residual over the support, metres
  double sigma_position = 0.0;  // 1-sigma: a plane's offset, a point's larger axis (metres)
  double sigma_angle = 0.0;     // 1-sigma of a plane's direction (radians; 0 for points)
};

struct LocalMap {
  std::vector<LocalFeature> features;
  std::vector<int> unexplained;  // observations within range that no feature explains
  // The features as an echoloc-map/1 map (ids are the feature indices).
  FeatureMap feature_map(const std::string& name = "local") const;
};

// Throws ConfigError for an invalid config. Observations beyond config.max_range or with no
// echo (range <= 0) are ignored. Deterministic; never prints.
LocalMap build_local_map(std::span<const Observation> observations, const LocalMapConfig& config = {});

}  // namespace echoloc
