#pragma once
// Internal to relocation/ (and its tests): many small least-squares terms over one pose
// (x, y, theta) as one Ceres residual block.
//
// A refinement's terms are one per match, 1-2 residuals each, a hundred or more of them. As
// residual blocks of their own, Ceres's work per block (adding it, allocating its cost
// function, evaluating it through its own checks, writing its Jacobian rows, freeing it)
// cost more than the terms themselves. Here one block evaluates them all, each
// autodifferentiated (Jet<double, 3>) as AutoDiffCostFunction would: a building5 drive's
// verification refinements (10-frame windows) ran 48 % fewer instructions, the same poses.
//
// A robust loss rho on a term's squared norm s = |r|^2 is applied as Ceres applies a
// LossFunction to a block of its own (its Corrector, for a concave rho: rho'' <= 0, as Huber
// and Cauchy): the term's residuals and Jacobian are scaled by sqrt(rho'(s)), and one more
// residual, sqrt(rho(s) - rho'(s) s) with a zero Jacobian (>= 0 for a concave rho), brings the
// term's cost to rho(s) / 2. The block's cost, gradient (rho' J^T r) and Gauss-Newton model
// (rho' J^T J) are then those of separate blocks, and so is every step the solver takes.
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include <ceres/ceres.h>

#include "relocation/pose_at.h"

namespace echoloc {

// Term: a functor  template <class T> bool operator()(const PoseAt<T>& pose, T* r) const  of
// kResiduals residuals r at pose = (x, y, theta) (relocation/pose_at.h: its rotation evaluated
// once for all terms). `loss` (nullptr: none) is not owned, must
// outlive the cost function and be concave (rho'' <= 0; Evaluate fails otherwise). With a loss
// each term has kResiduals + 1 residuals (the last is the cost's remainder).
template <class Term, int kResiduals>
class StackedCost final : public ceres::CostFunction {
 public:
  StackedCost(std::vector<Term> terms, const ceres::LossFunction* loss)
      : terms_(std::move(terms)), loss_(loss), rows_(kResiduals + (loss != nullptr ? 1 : 0)) {
    set_num_residuals(rows_ * static_cast<int>(terms_.size()));
    mutable_parameter_block_sizes()->push_back(3);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    double* jacobian = jacobians != nullptr ? jacobians[0] : nullptr;
    using Jet = ceres::Jet<double, 3>;
    const Jet jets[3] = {Jet(x[0], 0), Jet(x[1], 1), Jet(x[2], 2)};
    const PoseAt<Jet> pose(jets);  // the rotation once for all terms
    const PoseAt<double> value(x);
    for (std::size_t t = 0; t < terms_.size(); ++t) {
      double* r = residuals + rows_ * t;
      double* j = jacobian != nullptr ? jacobian + 3 * rows_ * t : nullptr;  // row-major, rows_ x 3
      Jet rj[kResiduals];
      if (j != nullptr) {
        if (!terms_[t](pose, rj)) return false;
        for (int i = 0; i < kResiduals; ++i) {
          r[i] = rj[i].a;
          for (int k = 0; k < 3; ++k) j[3 * i + k] = rj[i].v[k];
        }
      } else if (!terms_[t](value, r)) {
        return false;
      }
      if (loss_ == nullptr) continue;
      double s = 0.0;
      for (int i = 0; i < kResiduals; ++i) s += r[i] * r[i];
      double rho[3];
      loss_->Evaluate(s, rho);
      if (rho[2] > 0.0) return false;  // not concave: Ceres's correction would need more
      const double w = std::sqrt(rho[1]);
      for (int i = 0; i < kResiduals; ++i) r[i] *= w;
      r[kResiduals] = std::sqrt(std::max(0.0, rho[0] - rho[1] * s));
      if (j == nullptr) continue;
      for (int i = 0; i < 3 * kResiduals; ++i) j[i] *= w;
      for (int k = 0; k < 3; ++k) j[3 * kResiduals + k] = 0.0;
    }
    return true;
  }

 private:
  std::vector<Term> terms_;
  const ceres::LossFunction* loss_;
  int rows_;  // residuals per term
};

// The terms of a pose refinement, of one or more kinds (one StackedCost each), solved by
// Levenberg-Marquardt on the 3 x 3 normal equations with Ceres's TinySolver
// (ceres/tiny_solver.h): the trust-region update of Ceres's own Levenberg-Marquardt, without
// the full solver's per-solve preparation (programs, evaluators, linear solvers, summaries),
// which cost more than a small problem's iterations.
class PoseProblem {
 public:
  template <class Term, int kResiduals>
  void add(std::vector<Term> terms, const ceres::LossFunction* loss) {
    if (terms.empty()) return;
    costs_.push_back(std::make_unique<StackedCost<Term, kResiduals>>(std::move(terms), loss));
    rows_ += costs_.back()->num_residuals();
  }

  // From `pose` for up to max_iterations; false (pose unchanged) when the terms cannot be
  // evaluated there or the solution is not finite. Not thread-safe (scratch space): one
  // problem per solve.
  bool solve(double pose[3], int max_iterations) const;

  // For TinySolver: all terms' residuals and their Jacobian (column-major, rows x 3).
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 3 };
  int NumResiduals() const { return rows_; }
  bool operator()(const double* pose, double* residuals, double* jacobian) const;

 private:
  std::vector<std::unique_ptr<const ceres::CostFunction>> costs_;
  int rows_ = 0;
  mutable std::vector<double> rows_major_;  // one cost's Jacobian as Ceres writes it
};

}  // namespace echoloc
