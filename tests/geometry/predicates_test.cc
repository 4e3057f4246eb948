// The exact predicates under the sonar model (geometry/predicates.h): the floating-point filter
// of orientation() must agree with CGAL's exact predicate, also where the determinant is lost
// in rounding; and the annular sector's bounding box (geometry/distances.h).
#include "geometry/predicates.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "geometry/distances.h"

namespace echoloc {
namespace {

using V = Eigen::Vector2d;

TEST(Orientation, FilterAgreesWithTheExactPredicate) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-100, 100), unit(0, 1);
  int naive_wrong = 0;  // cases where the plain rounded determinant gets the sign wrong
  for (int k = 0; k < 20000; ++k) {
    const V p(coord(rng), coord(rng)), q(coord(rng), coord(rng));
    // r on the line pq up to a few ulps (near-degenerate: the filter must defer), or anywhere.
    const V r = k % 2 ? V(p + unit(rng) * (q - p)) : V(coord(rng), coord(rng));
    const V nudged = r + (k % 4 < 2 ? 0.0 : 1e-14) * V(1, -1);
    for (const V& x : {r, nudged}) {
      const int exact = detail::exact_orientation(p, q, x);
      ASSERT_EQ(detail::orientation(p, q, x), exact) << k;
      const double det = (q.x() - p.x()) * (x.y() - p.y()) - (q.y() - p.y()) * (x.x() - p.x());
      naive_wrong += (det > 0) - (det < 0) != exact;
    }
  }
  // Exactly collinear points, where the rounded determinant may have either sign.
  EXPECT_EQ(detail::orientation(V(0.1, 0.1), V(0.3, 0.3), V(0.7, 0.7)), 0);
  EXPECT_EQ(detail::orientation(V(0, 0), V(1, 0), V(2, 1e-300)), 1);
  EXPECT_EQ(detail::orientation(V(0, 0), V(1, 0), V(2, -1e-300)), -1);
  EXPECT_GT(naive_wrong, 100);  // the near-degenerate cases were hard ones
}

// The box holds every sampled point of the sector and no side lies beyond them by more than
// the sampling's sag.
void expect_holds_and_touches(const V& c, double r0, double r1, double a0, double a1, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  const Eigen::AlignedBox2d box = sector_box(c, r0, r1, a0, a1);
  Eigen::AlignedBox2d sampled;
  for (int s = 0; s <= 400; ++s) {
    const double a = a0 + (a1 - a0) * s / 400.0;
    for (double r : {r0, r0 + unit(rng) * (r1 - r0), r1}) {  // the extremes lie on the arcs
      const V x = c + r * V(std::cos(a), std::sin(a));
      sampled.extend(x);
      ASSERT_TRUE(box.exteriorDistance(x) < 1e-9) << a0 << " " << a1;
    }
  }
  const double sag = r1 * (1.0 - std::cos(0.5 * (a1 - a0) / 400.0)) + 1e-9;
  EXPECT_LE((box.min() - sampled.min()).cwiseAbs().maxCoeff(), sag) << a0 << " " << a1;
  EXPECT_LE((box.max() - sampled.max()).cwiseAbs().maxCoeff(), sag) << a0 << " " << a1;
}

TEST(SectorBox, HoldsTheSectorAndTouchesIt) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-20, 20), radius(0, 10), angle(-10, 10), span(0, 7);
  for (int k = 0; k < 500; ++k) {
    const double r0 = radius(rng), a0 = angle(rng);
    expect_holds_and_touches(V(coord(rng), coord(rng)), r0, r0 + radius(rng), a0, a0 + span(rng), rng);
  }
}

// Spans where the sweep test of the axis directions changes form (none, half a turn, a whole
// one), and sectors that start or end on an axis direction.
TEST(SectorBox, HoldsTheSectorAtTheAwkwardSpans) {
  std::mt19937_64 rng(12);
  const double pi = std::numbers::pi;
  for (const double span : {0.0, 1e-9, 0.5 * pi, pi - 1e-9, pi, pi + 1e-9, 1.5 * pi, 2 * pi - 1e-9})
    for (const double a0 : {0.0, 0.5 * pi, -pi, 0.3, -2.0})
      expect_holds_and_touches(V(1.0, -2.0), 0.5, 3.0, a0, a0 + span, rng);
}

}  // namespace
}  // namespace echoloc
