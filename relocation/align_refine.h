#pragma once
// Internal to relocation/align*.cc (and its tests): step 4 of map-vs-map alignment, the
// least-squares refinement of the pose (x, y, theta) of the local map in the global frame from
// matched features, with Ceres's TinySolver (autodiff, optional Huber loss;
// relocation/stacked_cost.h).
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose2.h"
#include "relocation/pose_at.h"

namespace echoloc::alignment {

// A local point feature p (corner, edge, cylinder centre) matched to the global point q.
// With pose = (x, y, theta), R(theta) the rotation and t = (x, y):
//   r = R(theta) * p + t - q                                           (2 residuals, metres)
struct PointToPointError {
  PointToPointError(const Eigen::Vector2d& p, const Eigen::Vector2d& q) : p(p), q(q) {}

  template <typename T>
  bool operator()(const PoseAt<T>& pose, T* r) const {
    pose.apply(p, r);
    r[0] -= q.x();
    r[1] -= q.y();
    return true;
  }
  template <typename T>
  bool operator()(const T* pose, T* r) const {
    return (*this)(PoseAt<T>(pose), r);
  }

  Eigen::Vector2d p, q;
};

// An endpoint e of a local plane matched to the global plane's line { x : n . x = c }, |n| = 1:
//   r = n . (R(theta) * e + t) - c                                     (1 residual, metres)
// Both endpoints of a local plane give one residual each, so the plane constrains its
// direction and its offset but not the position along the wall.
struct PointToLineError {
  PointToLineError(const Eigen::Vector2d& e, const Eigen::Vector2d& n, double c) : e(e), n(n), c(c) {}

  template <typename T>
  bool operator()(const PoseAt<T>& pose, T* r) const {
    T x[2];
    pose.apply(e, x);
    r[0] = n.x() * x[0] + n.y() * x[1] - c;
    return true;
  }
  template <typename T>
  bool operator()(const T* pose, T* r) const {
    return (*this)(PoseAt<T>(pose), r);
  }

  Eigen::Vector2d e, n;
  double c;
};

struct PointTerm {
  Eigen::Vector2d local, global;
};
struct LineTerm {
  Eigen::Vector2d endpoint;  // local frame
  Eigen::Vector2d n;         // global line { x : n . x = c }
  double c;
};

// Minimises the sum of rho(|r|^2) over all terms, starting at `initial`; rho is Huber with
// scale `loss_scale` (metres), or the identity when loss_scale is 0. Silent; theta wrapped.
Pose2 refine_pose(const Pose2& initial, const std::vector<PointTerm>& points, const std::vector<LineTerm>& lines,
                  double loss_scale);

}  // namespace echoloc::alignment
