#pragma once
// The cells of a unit grid that a segment crosses, in order (Amanatides and Woo, "A fast voxel
// traversal algorithm", Eurographics 1987): cell (i, j) is [i, i + 1) x [j, j + 1).
#include <cmath>
#include <cstdlib>
#include <limits>

#include <Eigen/Core>

namespace echoloc {

// Calls visit(i, j) for every cell the segment p -> q (in cell units) crosses, p's cell first
// and q's last; stops as soon as visit returns false. Returns whether it reached q's cell.
template <class Visit>
bool walk_cells(const Eigen::Vector2d& p, const Eigen::Vector2d& q, Visit&& visit) {
  const Eigen::Vector2d d = q - p;
  int i = static_cast<int>(std::floor(p.x())), j = static_cast<int>(std::floor(p.y()));
  const int i1 = static_cast<int>(std::floor(q.x())), j1 = static_cast<int>(std::floor(q.y()));
  const int si = d.x() > 0 ? 1 : -1, sj = d.y() > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // The parameter t in [0, 1] along p -> q at the next vertical and horizontal cell boundary.
  const double dti = d.x() != 0.0 ? std::abs(1.0 / d.x()) : kInf, dtj = d.y() != 0.0 ? std::abs(1.0 / d.y()) : kInf;
  double ti = d.x() != 0.0 ? (si > 0 ? i + 1 - p.x() : p.x() - i) * dti : kInf;
  double tj = d.y() != 0.0 ? (sj > 0 ? j + 1 - p.y() : p.y() - j) * dtj : kInf;
  for (int n = std::abs(i1 - i) + std::abs(j1 - j);; --n) {
    if (!visit(i, j)) return false;
    if (n == 0) return true;
    if (ti < tj) {
      i += si;
      ti += dti;
    } else {
      j += sj;
      tj += dtj;
    }
  }
}

}  // namespace echoloc
