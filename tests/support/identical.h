#pragma once
// Bitwise comparison of two relocation results, for the tests that a thread count never
// changes an answer.
#include <gtest/gtest.h>

#include "relocation/solution.h"

namespace echoloc::testing {

// Same solutions in the same order, poses and residuals equal to the bit (not near), same match
// counts and cluster sizes, and the same refinements run.
inline void expect_identical(const RelocationResult& a, const RelocationResult& b) {
  ASSERT_EQ(a.solutions.size(), b.solutions.size());
  for (std::size_t s = 0; s < a.solutions.size(); ++s) {
    EXPECT_EQ(a.solutions[s].pose.x, b.solutions[s].pose.x);
    EXPECT_EQ(a.solutions[s].pose.y, b.solutions[s].pose.y);
    EXPECT_EQ(a.solutions[s].pose.theta, b.solutions[s].pose.theta);
    EXPECT_EQ(a.solutions[s].matches, b.solutions[s].matches);
    EXPECT_EQ(a.solutions[s].rms, b.solutions[s].rms);
    EXPECT_EQ(a.solutions[s].cluster_size, b.solutions[s].cluster_size);
  }
  EXPECT_EQ(a.stats.refined, b.stats.refined);
}

}  // namespace echoloc::testing
