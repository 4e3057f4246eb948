// segment_spans (pipeline/batch.h) against the loop batch and evaluate ran before it, over
// seeded random log lengths, windows and strides; and its ConfigErrors.
#include "pipeline/batch.h"

#include <random>

#include <gtest/gtest.h>

#include "geometry/errors.h"

namespace echoloc {
namespace {

TEST(SegmentSpans, AreTheWindowsEndingAtEveryStrideFromTheFirstFullOne) {
  std::mt19937 rng(3030);
  for (int trial = 0; trial < 500; ++trial) {
    const int frames = 1 + int(rng() % 300), window = 1 + int(rng() % frames), stride = 1 + int(rng() % 40);
    std::vector<SegmentSpan> expected;
    for (int last = window - 1; last < frames; last += stride) expected.push_back({last - window + 1, last});
    const std::vector<SegmentSpan> got = segment_spans(frames, window, stride);
    ASSERT_EQ(got.size(), expected.size()) << frames << " " << window << " " << stride;
    EXPECT_EQ(int(got.size()), (frames - window) / stride + 1);
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].first, expected[k].first);
      EXPECT_EQ(got[k].last, expected[k].last);
    }
  }
  EXPECT_EQ(segment_spans(10, 10, 2147483647).size(), 1u) << "no overflow past the last frame";
}

TEST(SegmentSpans, RejectsWindowsAndStridesOutOfRange) {
  EXPECT_THROW(segment_spans(10, 0, 1), ConfigError);
  EXPECT_THROW(segment_spans(10, 1, 0), ConfigError);
  EXPECT_THROW(segment_spans(10, 11, 1), ConfigError);
}

}  // namespace
}  // namespace echoloc
