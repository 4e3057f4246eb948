#pragma once
// Checks a Ceres cost function's Jacobian against central differences of its own residuals.
#include <string>

#include <ceres/ceres.h>

namespace echoloc::testing {

// `cost` has one parameter block, the pose (x, y, theta). Each Jacobian entry must agree with
// the central difference (step 1e-6) to 1e-6 of the largest entry (at least 1e-6).
void expect_jacobian_matches_central_differences(const ceres::CostFunction& cost, const double pose[3],
                                                 const std::string& what = "");

}  // namespace echoloc::testing
