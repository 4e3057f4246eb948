#include "maps/fit.h"

#include <cmath>

#include <Eigen/Dense>

namespace echoloc {

void Moments::add(const Eigen::Vector2d& p) {
  Moments one;
  one.n = 1.0;
  one.mean = p;
  merge(one);
}

void Moments::merge(const Moments& other) {
  if (other.n <= 0.0) return;
  if (n <= 0.0) {
    *this = other;
    return;
  }
  const double total = n + other.n;
  const Eigen::Vector2d delta = other.mean - mean;
  mean += delta * (other.n / total);
  scatter += other.scatter + delta * delta.transpose() * (n * other.n / total);
  n = total;
}

Eigen::Vector2d Moments::direction() const {
  const double a = scatter(0, 0), b = scatter(0, 1), c = scatter(1, 1);
  if (a + c <= 0.0) return Eigen::Vector2d::UnitX();
  const double angle = 0.5 * std::atan2(2.0 * b, a - c);
  return {std::cos(angle), std::sin(angle)};
}

double Moments::mse() const {
  if (n <= 0.0) return 0.0;
  const double a = scatter(0, 0), b = scatter(0, 1), c = scatter(1, 1);
  const double smallest = 0.5 * (a + c) - std::hypot(0.5 * (a - c), b);
  return std::max(0.0, smallest) / n;
}

Moments moments_of(std::span<const Eigen::Vector2d> points) {
  Moments m;
  for (const Eigen::Vector2d& p : points) m.add(p);
  return m;
}

Eigen::Vector2d project_on_line(const Eigen::Vector2d& p, const Eigen::Vector2d& origin,
                                const Eigen::Vector2d& direction) {
  return origin + direction * (p - origin).dot(direction);
}

double line_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& origin, const Eigen::Vector2d& direction) {
  const Eigen::Vector2d d = p - origin;
  return std::abs(d.x() * direction.y() - d.y() * direction.x());
}

std::optional<CircleFit> fit_circle(std::span<const Eigen::Vector2d> points) {
  const int n = static_cast<int>(points.size());
  if (n < 3) return std::nullopt;
  // Kasa: [x y 1] [D E F]^T = -(x^2 + y^2), centred on the first point for conditioning.
  const Eigen::Vector2d origin = points[0];
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d q = points[i] - origin;
    A.row(i) << q.x(), q.y(), 1.0;
    rhs(i) = -q.squaredNorm();
  }
  const Eigen::Matrix3d normal = A.transpose() * A;
  Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  if (ldlt.info() != Eigen::Success || std::abs(normal.determinant()) < 1e-12 * std::pow(normal.trace(), 3))
    return std::nullopt;
  const Eigen::Vector3d def = ldlt.solve(A.transpose() * rhs);
  Eigen::Vector2d c = -0.5 * def.head<2>();
  double r2 = c.squaredNorm() - def(2);
  if (!(r2 > 0.0) || !c.allFinite()) return std::nullopt;
  double r = std::sqrt(r2);
  // Gauss-Newton on e_i = |q_i - c| - r, unknowns (c, r).
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jte = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d d = points[i] - origin - c;
      const double len = d.norm();
      if (len <= 0.0) return std::nullopt;
      const Eigen::Vector3d J(-d.x() / len, -d.y() / len, -1.0);
      const double e = len - r;
      JtJ += J * J.transpose();
      Jte += J * e;
    }
    const Eigen::Vector3d step = JtJ.ldlt().solve(-Jte);
    if (!step.allFinite()) return std::nullopt;
    c += step.head<2>();
    r += step(2);
    if (step.norm() < 1e-9) break;
  }
  if (!(r > 0.0)) return std::nullopt;
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points) {
    const double e = (p - origin - c).norm() - r;
    sum += e * e;
  }
  return CircleFit{origin + c, r, std::sqrt(sum / n)};
}

}  // namespace echoloc
