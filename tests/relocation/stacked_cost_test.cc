// Many terms as one residual block (relocation/stacked_cost.h): the same cost, gradient,
// Gauss-Newton model and solution as one block per term with the loss given to Ceres; and
// PoseProblem, which solves stacked blocks with TinySolver, reaches Ceres's solution.
#include "relocation/stacked_cost.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "relocation/align_refine.h"
#include "support/jacobians.h"

namespace echoloc {
namespace {

using alignment::PointToPointError;
using V = Eigen::Vector2d;

// Points p_k and their images under `truth`, most moved by a few centimetres and one in four by
// decimetres: with a 5 cm loss scale, terms on both sides of the loss's bend.
std::vector<PointToPointError> terms(const Pose2& truth, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::normal_distribution<double> small(0.0, 0.02), large(0.0, 0.3);
  std::vector<PointToPointError> out;
  for (int k = 0; k < 40; ++k) {
    const V p(u(rng), u(rng));
    std::normal_distribution<double>& noise = k % 4 == 0 ? large : small;
    out.emplace_back(p, truth.transform(p) + V(noise(rng), noise(rng)));
  }
  return out;
}

// One problem over `pose`: the terms as one block each with `loss`, or stacked as one block.
std::unique_ptr<ceres::Problem> problem(const std::vector<PointToPointError>& ts, ceres::LossFunction* loss,
                                        bool stacked, double* pose) {
  ceres::Problem::Options options;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto p = std::make_unique<ceres::Problem>(options);
  if (stacked) {
    p->AddResidualBlock(new StackedCost<PointToPointError, 2>(ts, loss), nullptr, pose);
    return p;
  }
  for (const PointToPointError& t : ts)
    p->AddResidualBlock(new ceres::AutoDiffCostFunction<PointToPointError, 2, 3>(new PointToPointError(t)), loss, pose);
  return p;
}

struct Loss {
  std::string name;
  std::unique_ptr<ceres::LossFunction> loss;  // nullptr: plain least squares
};

std::vector<Loss> losses() {
  std::vector<Loss> out;
  out.push_back({"none", nullptr});
  out.push_back({"huber", std::make_unique<ceres::HuberLoss>(0.05)});
  out.push_back({"cauchy", std::make_unique<ceres::CauchyLoss>(0.05)});
  return out;
}

TEST(StackedCost, HasTheCostAndGradientOfOneBlockPerTermWithTheLoss) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> xy(-3.0, 3.0), th(-3.1, 3.1), off(-0.05, 0.05);
  for (const Loss& l : losses()) {
    int bent = 0, straight = 0;  // terms beyond and within the loss scale
    for (int trial = 0; trial < 20; ++trial) {
      const Pose2 truth{xy(rng), xy(rng), th(rng)};
      const std::vector<PointToPointError> ts = terms(truth, rng);
      double pose[3] = {truth.x + off(rng), truth.y + off(rng), truth.theta + 0.2 * off(rng)};
      for (const PointToPointError& t : ts) {
        double r[2];
        t(pose, r);
        (std::hypot(r[0], r[1]) > 0.05 ? bent : straight) += 1;
      }
      double cost[2];
      std::vector<double> gradient[2];
      for (int stacked = 0; stacked < 2; ++stacked) {
        const auto p = problem(ts, l.loss.get(), stacked == 1, pose);
        ASSERT_TRUE(
            p->Evaluate(ceres::Problem::EvaluateOptions(), &cost[stacked], nullptr, &gradient[stacked], nullptr));
      }
      EXPECT_NEAR(cost[1], cost[0], 1e-12 * cost[0]) << l.name;
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(gradient[1][k], gradient[0][k], 1e-9 * (1.0 + std::abs(gradient[0][k]))) << l.name << " " << k;
    }
    EXPECT_GT(bent, 100) << l.name;  // both sides of the bend were compared
    EXPECT_GT(straight, 100) << l.name;
  }
}

// J^T J of a problem's Jacobian (Problem::Evaluate's compressed rows) over its 3 parameters.
Eigen::Matrix3d normal_matrix(const ceres::CRSMatrix& j) {
  Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
  for (int row = 0; row < j.num_rows; ++row)
    for (int a = j.rows[row]; a < j.rows[row + 1]; ++a)
      for (int b = j.rows[row]; b < j.rows[row + 1]; ++b) n(j.cols[a], j.cols[b]) += j.values[a] * j.values[b];
  return n;
}

TEST(StackedCost, HasTheGaussNewtonModelOfOneBlockPerTermWithTheLoss) {
  // Ceres linearises a block with a loss as sqrt(rho') r, sqrt(rho') J (a concave rho): the
  // stacked block must give the solver the same normal equations, J^T J and J^T r.
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> xy(-3.0, 3.0), th(-3.1, 3.1), off(-0.05, 0.05);
  for (const Loss& l : losses())
    for (int trial = 0; trial < 20; ++trial) {
      const Pose2 truth{xy(rng), xy(rng), th(rng)};
      const std::vector<PointToPointError> ts = terms(truth, rng);
      double pose[3] = {truth.x + off(rng), truth.y + off(rng), truth.theta + 0.2 * off(rng)};
      Eigen::Matrix3d n[2];
      for (int stacked = 0; stacked < 2; ++stacked) {
        const auto p = problem(ts, l.loss.get(), stacked == 1, pose);
        ceres::CRSMatrix jacobian;
        ASSERT_TRUE(p->Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &jacobian));
        n[stacked] = normal_matrix(jacobian);
      }
      EXPECT_LT((n[1] - n[0]).norm(), 1e-10 * n[0].norm()) << l.name << "\n" << n[1] << "\n" << n[0];
    }
}

TEST(StackedCost, ReachesTheMinimumOfOneBlockPerTerm) {
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> xy(-3.0, 3.0), th(-3.1, 3.1), off(-0.3, 0.3);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.function_tolerance = options.gradient_tolerance = options.parameter_tolerance = 1e-14;
  options.max_num_iterations = 100;
  for (const Loss& l : losses())
    for (int trial = 0; trial < 20; ++trial) {
      const Pose2 truth{xy(rng), xy(rng), th(rng)};
      const std::vector<PointToPointError> ts = terms(truth, rng);
      const double start[3] = {truth.x + off(rng), truth.y + off(rng), truth.theta + 0.5 * off(rng)};
      double solved[2][3];
      for (int stacked = 0; stacked < 2; ++stacked) {
        std::copy(start, start + 3, solved[stacked]);
        const auto p = problem(ts, l.loss.get(), stacked == 1, solved[stacked]);
        ceres::Solver::Summary summary;
        ceres::Solve(options, p.get(), &summary);
        ASSERT_TRUE(summary.IsSolutionUsable()) << l.name;
      }
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(solved[1][k], solved[0][k], 1e-9) << l.name << " " << k;
      // PoseProblem stops, as Ceres does by default, at a relative cost change of 1e-6: within
      // a tenth of a millimetre (and of a milliradian) of the exact minimum, 2e-5 at worst here.
      PoseProblem tiny;
      tiny.add<PointToPointError, 2>(ts, l.loss.get());
      double pose[3] = {start[0], start[1], start[2]};
      ASSERT_TRUE(tiny.solve(pose, 100)) << l.name;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(pose[k], solved[0][k], 1e-4) << l.name << " " << k;
      // ... and near the truth (the large offsets are one term in four).
      EXPECT_NEAR(solved[1][0], truth.x, 0.1) << l.name;
      EXPECT_NEAR(solved[1][1], truth.y, 0.1) << l.name;
    }
}

TEST(StackedCost, WithoutALossIsTheTermsStacked) {
  std::mt19937_64 rng(53);
  std::uniform_real_distribution<double> xy(-3.0, 3.0), th(-3.1, 3.1);
  const Pose2 truth{xy(rng), xy(rng), th(rng)};
  const std::vector<PointToPointError> ts = terms(truth, rng);
  const StackedCost<PointToPointError, 2> cost(ts, nullptr);
  ASSERT_EQ(cost.num_residuals(), 2 * static_cast<int>(ts.size()));
  const double pose[3] = {xy(rng), xy(rng), th(rng)};
  const double* parameters[] = {pose};
  std::vector<double> r(cost.num_residuals());
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), nullptr));
  for (std::size_t t = 0; t < ts.size(); ++t) {
    double own[2];
    ts[t](pose, own);
    EXPECT_EQ(r[2 * t], own[0]);
    EXPECT_EQ(r[2 * t + 1], own[1]);
  }
  testing::expect_jacobian_matches_central_differences(cost, pose, "no loss");
}

TEST(StackedCost, RefusesALossThatIsNotConcave) {
  // TolerantLoss is convex: Ceres would correct its Jacobian beyond a scaling.
  const Pose2 truth{1.0, 2.0, 0.5};
  std::mt19937_64 rng(59);
  ceres::TolerantLoss tolerant(0.01, 0.01);
  const StackedCost<PointToPointError, 2> cost(terms(truth, rng), &tolerant);
  const double pose[3] = {truth.x + 0.3, truth.y, truth.theta};
  const double* parameters[] = {pose};
  std::vector<double> r(cost.num_residuals());
  EXPECT_FALSE(cost.Evaluate(parameters, r.data(), nullptr));
}

TEST(PoseProblem, StacksItsBlocksColumnMajor) {
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const Pose2 truth{0.5, -1.0, 0.3};
  const std::vector<PointToPointError> points = terms(truth, rng);
  std::vector<alignment::PointToLineError> lines;
  for (int k = 0; k < 5; ++k) lines.emplace_back(V(u(rng), u(rng)), V(0.6, 0.8), u(rng));
  ceres::HuberLoss huber(0.05);
  PoseProblem problem;
  problem.add<PointToPointError, 2>(points, &huber);
  problem.add<alignment::PointToLineError, 1>(lines, nullptr);
  problem.add<alignment::PointToLineError, 1>({}, nullptr);  // no terms: no block
  const StackedCost<PointToPointError, 2> a(points, &huber);
  const StackedCost<alignment::PointToLineError, 1> b(lines, nullptr);
  ASSERT_EQ(problem.NumResiduals(), a.num_residuals() + b.num_residuals());
  const int n = problem.NumResiduals();
  const double pose[3] = {0.4, -0.9, 0.25};
  const double* parameters[] = {pose};
  std::vector<double> r(n), j(3 * n), ra(a.num_residuals()), ja(3 * a.num_residuals()), rb(b.num_residuals()),
      jb(3 * b.num_residuals());
  ASSERT_TRUE(problem(pose, r.data(), j.data()));
  double* jas[] = {ja.data()};
  double* jbs[] = {jb.data()};
  ASSERT_TRUE(a.Evaluate(parameters, ra.data(), jas));
  ASSERT_TRUE(b.Evaluate(parameters, rb.data(), jbs));
  const int na = a.num_residuals();
  for (int i = 0; i < n; ++i) {
    const bool first = i < na;
    const int row = first ? i : i - na;
    EXPECT_EQ(r[i], first ? ra[row] : rb[row]) << i;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(j[k * n + i], first ? ja[3 * row + k] : jb[3 * row + k]) << i << " " << k;
  }
}

TEST(PoseProblem, LeavesThePoseOfNoTermsAlone) {
  const PoseProblem empty;
  double pose[3] = {1.0, 2.0, 3.0};
  EXPECT_TRUE(empty.solve(pose, 20));
  EXPECT_EQ(pose[0], 1.0);
  EXPECT_EQ(pose[1], 2.0);
  EXPECT_EQ(pose[2], 3.0);
}

}  // namespace
}  // namespace echoloc
