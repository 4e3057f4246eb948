#include "relocation/align_refine.h"

#include <utility>

#include "relocation/stacked_cost.h"

namespace echoloc::alignment {

Pose2 refine_pose(const Pose2& initial, const std::vector<PointTerm>& points, const std::vector<LineTerm>& lines,
                  double loss_scale) {
  if (points.empty() && lines.empty()) return initial;
  double pose[3] = {initial.x, initial.y, initial.theta};
  ceres::HuberLoss huber(loss_scale > 0.0 ? loss_scale : 1.0);
  const ceres::LossFunction* loss = loss_scale > 0.0 ? &huber : nullptr;
  // One stacked block per kind of term, the loss on each term (relocation/stacked_cost.h).
  std::vector<PointToPointError> point_terms;
  for (const PointTerm& t : points) point_terms.emplace_back(t.local, t.global);
  std::vector<PointToLineError> line_terms;
  for (const LineTerm& t : lines) line_terms.emplace_back(t.endpoint, t.n, t.c);
  PoseProblem problem;
  problem.add<PointToPointError, 2>(std::move(point_terms), loss);
  problem.add<PointToLineError, 1>(std::move(line_terms), loss);
  if (!problem.solve(pose, 25)) return initial;  // solve() leaves only finite poses
  return {pose[0], pose[1], wrap_angle(pose[2])};
}

}  // namespace echoloc::alignment
