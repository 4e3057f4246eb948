#include "relocation/stacked_cost.h"

#include <ceres/tiny_solver.h>

namespace echoloc {

bool PoseProblem::operator()(const double* pose, double* residuals, double* jacobian) const {
  const double* parameters[] = {pose};
  int row = 0;
  for (const auto& cost : costs_) {
    const int m = cost->num_residuals();
    if (jacobian == nullptr) {
      if (!cost->Evaluate(parameters, residuals + row, nullptr)) return false;
    } else {
      rows_major_.resize(3 * static_cast<std::size_t>(m));
      double* jacobians[] = {rows_major_.data()};
      if (!cost->Evaluate(parameters, residuals + row, jacobians)) return false;
      for (int i = 0; i < m; ++i)
        for (int k = 0; k < 3; ++k) jacobian[k * rows_ + row + i] = rows_major_[3 * i + k];
    }
    row += m;
  }
  return true;
}

bool PoseProblem::solve(double pose[3], int max_iterations) const {
  if (rows_ == 0) return true;
  // Ceres's default stopping rule, a relative cost change below 1e-6; TinySolver's is
  // absolute, on twice the cost: scaled by the starting cost.
  std::vector<double> r(rows_);
  if (!(*this)(pose, r.data(), nullptr)) return false;
  double cost = 0.0;
  for (double v : r) cost += v * v;
  ceres::TinySolver<PoseProblem> solver;
  solver.options.max_num_iterations = max_iterations;
  solver.options.function_tolerance = 1e-6 * cost;
  Eigen::Vector3d x(pose[0], pose[1], pose[2]);
  solver.Solve(*this, &x);
  if (!x.allFinite()) return false;
  for (int k = 0; k < 3; ++k) pose[k] = x[k];
  return true;
}

}  // namespace echoloc
