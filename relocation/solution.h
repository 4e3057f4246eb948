#pragma once
// What a relocation (or an alignment) returns: ranked candidate poses.
#include <vector>

#include "geometry/pose2.h"

namespace echoloc {

// One observation explained by one target.
struct Match {
  int observation = 0;  // index into the observations searched (alignment: local feature index)
  int target = 0;       // scene target index = map feature index
  double residual = 0;  // R - R_hat (alignment: distance between matched features)
};

// One keyframe of a segment refined as a trajectory (relocation/trajectory.h): the last frame's
// robot pose as that keyframe's returns place it, and the keyframe's odometry path length to the
// last frame.
struct KeyframePose {
  Pose2 pose;
  double travelled = 0.0;
};

struct Solution {
  Pose2 pose;            // robot pose at the last frame (alignment: local origin) in the map frame
  int matches = 0;       // K: observations (features) explained
  double rms = 0.0;      // root-mean-square residual of the matches after refinement
  int cluster_size = 1;  // how many refined hypotheses the clustering merged into this one
  std::vector<Match> assignment;
  std::vector<KeyframePose> trajectory;  // a segment refined as a trajectory, the last keyframe first; else empty
};

struct SearchStats {
  long long pairings = 0;           // return pair x target pair combinations considered
  long long constraint_passed = 0;  // pairings surviving the binary constraints
  long long trial_poses = 0;        // poses generated
  long long feasible_poses = 0;     // poses passing step 2
  long long refined = 0;            // least-squares refinements run

  SearchStats& operator+=(const SearchStats& o) {
    pairings += o.pairings;
    constraint_passed += o.constraint_passed;
    trial_poses += o.trial_poses;
    feasible_poses += o.feasible_poses;
    refined += o.refined;
    return *this;
  }
};

struct RelocationResult {
  std::vector<Solution> solutions;  // best first: most matches, then smallest rms
  bool complete = true;             // false if a deadline stopped the search early
  // A segment whose best pose another place explains nearly as well (pipeline/segment_relocation.h):
  // the rivals are among the solutions.
  bool ambiguous = false;
  SearchStats stats;
};

}  // namespace echoloc
