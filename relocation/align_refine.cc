#include "relocation/align_refine.h"

namespace echoloc::alignment {

Pose2 refine_pose(const Pose2& initial, const std::vector<PointTerm>& points,
                  const std::vector<LineTerm>& lines, double loss_scale) {
  double pose[3] = {initial.x, initial.y, initial.theta};

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::HuberLoss huber(loss_scale > 0.0 ? loss_scale : 1.0);
  ceres::LossFunction* loss = loss_scale > 0.0 ? &huber : nullptr;
  for (const PointTerm& t : points) {
    problem.AddResidualBlock(PointToPointError::Create(t.local, t.global), loss, pose);
  }
  for (const LineTerm& t : lines) {
    problem.AddResidualBlock(PointToLineError::Create(t.endpoint, t.n, t.c), loss, pose);
  }
  if (problem.NumResidualBlocks() == 0) return initial;

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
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
