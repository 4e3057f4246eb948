#include "support/jacobians.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace echoloc::testing {

void expect_jacobian_matches_central_differences(const ceres::CostFunction& cost, const double pose[3],
                                                 const std::string& what) {
  const int m = cost.num_residuals();
  ASSERT_EQ(cost.parameter_block_sizes().size(), 1u) << what;
  ASSERT_EQ(cost.parameter_block_sizes()[0], 3) << what;
  std::vector<double> r(m), jacobian(m * 3);
  const double* parameters[] = {pose};
  double* jacobians[] = {jacobian.data()};
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians)) << what;
  double scale = 1.0;
  for (double v : jacobian) scale = std::max(scale, std::abs(v));
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    double plus[3] = {pose[0], pose[1], pose[2]}, minus[3] = {pose[0], pose[1], pose[2]};
    plus[k] += h;
    minus[k] -= h;
    std::vector<double> rp(m), rm(m);
    const double* pp[] = {plus};
    const double* pm[] = {minus};
    ASSERT_TRUE(cost.Evaluate(pp, rp.data(), nullptr)) << what;
    ASSERT_TRUE(cost.Evaluate(pm, rm.data(), nullptr)) << what;
    for (int i = 0; i < m; ++i) {
      const double numeric = (rp[i] - rm[i]) / (2.0 * h);
      EXPECT_NEAR(jacobian[i * 3 + k], numeric, 1e-6 * scale)
          << what << ": residual " << i << ", parameter " << k << " at (" << pose[0] << ", " << pose[1] << ", "
          << pose[2] << ")";
    }
  }
}

}  // namespace echoloc::testing
