#include "relocation/align_refine.h"

#include <ceres/ceres.h>

#include <utility>

#include "relocation/stacked_cost.h"

namespace echoloc::alignment {

Pose2 refine_pose(const Pose2& initial, const std::vector<PointTerm>& points,
                  const std::vector<LineTerm>& lines, double loss_scale) {
  if (points.empty() && lines.empty()) return initial;
  double pose[3] = {initial.x, initial.y, initial.theta};
  ceres::HuberLoss huber(loss_scale > 0.0 ? loss_scale : 1.0);
  const ceres::LossFunction* loss = loss_scale > 0.0 ? &huber : nullptr;
  // One residual block per kind of term, the loss on each term (relocation/stacked_cost.h).
  ceres::Problem problem;
  if (!points.empty()) {
    std::vector<PointToPointError> terms;
    for (const PointTerm& t : points) terms.emplace_back(t.local, t.global);
    problem.AddResidualBlock(new StackedCost<PointToPointError, 2>(std::move(terms), loss), nullptr, pose);
  }
  if (!lines.empty()) {
    std::vector<PointToLineError> terms;
    for (const LineTerm& t : lines) terms.emplace_back(t.endpoint, t.n, t.c);
    problem.AddResidualBlock(new StackedCost<PointToLineError, 1>(std::move(terms), loss), nullptr, pose);
  }

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // three parameters: a 3 x 3 system
  options.max_num_iterations = 25;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  Pose2 refined{pose[0], pose[1], wrap_angle(pose[2])};
  return refined.finite() ? refined : initial;
}

}  // namespace echoloc::alignment
