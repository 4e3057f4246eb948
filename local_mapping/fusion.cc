#include "local_mapping/fusion.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>

namespace echoloc::fusion {

int common_tangents(const Ray& a, const Ray& b, Line out[2]) {
  const Eigen::Vector2d d = a.s - b.s;
  const double length = d.norm();
  const double dr = b.range - a.range;
  if (!(length > 0.0) || std::abs(dr) > length) return 0;
  // n . d = R_b - R_a: the normal makes the angle acos(dr / |d|) with d, on either side: d's
  // direction turned by that angle's cosine and sine (no trigonometry).
  const double cos_spread = dr / length, sin_spread = std::sqrt(std::max(0.0, 1.0 - cos_spread * cos_spread));
  const Eigen::Vector2d u = d / length;
  for (int k = 0; k < 2; ++k) {
    const double s = k == 0 ? sin_spread : -sin_spread;
    out[k].n = {u.x() * cos_spread - u.y() * s, u.y() * cos_spread + u.x() * s};
    out[k].c = out[k].n.dot(a.s) + a.range;
  }
  return cos_spread < 1.0 ? 2 : 1;
}

int common_points(const Ray& a, const Ray& b, Eigen::Vector2d out[2]) {
  const Eigen::Vector2d d = b.s - a.s;
  const double length = d.norm();
  if (!(length > 0.0) || length > a.range + b.range || length < std::abs(a.range - b.range)) return 0;
  // Along d from a: x = (|d|^2 + R_a^2 - R_b^2) / 2|d|; across: h = sqrt(R_a^2 - x^2).
  const double x = (length * length + a.range * a.range - b.range * b.range) / (2.0 * length);
  const double h = std::sqrt(std::max(0.0, a.range * a.range - x * x));
  const Eigen::Vector2d along = d / length, across(-along.y(), along.x());
  out[0] = a.s + x * along + h * across;
  out[1] = a.s + x * along - h * across;
  return h > 0.0 ? 2 : 1;
}

LineFit fit_line(std::span<const Ray> rays, const Line& start) {
  // Weighted means of s and R: c(phi) = n . s_bar + R_bar minimises over c for any phi.
  double wsum = 0.0, rbar = 0.0;
  Eigen::Vector2d sbar = Eigen::Vector2d::Zero();
  for (const Ray& r : rays) {
    const double w = 1.0 / (r.tolerance * r.tolerance);
    wsum += w;
    sbar += w * r.s;
    rbar += w * r.range;
  }
  sbar /= wsum;
  rbar /= wsum;
  // f(phi) = sum w (n . ds + dR)^2 with ds = s - s_bar, dR = R - R_bar: Newton on phi.
  double phi = std::atan2(start.n.y(), start.n.x());
  double curvature = 0.0;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Vector2d n(std::cos(phi), std::sin(phi)), dn(-n.y(), n.x());
    double g = 0.0, h = 0.0;
    curvature = 0.0;
    for (const Ray& r : rays) {
      const double w = 1.0 / (r.tolerance * r.tolerance);
      const Eigen::Vector2d ds = r.s - sbar;
      const double e = n.dot(ds) + (r.range - rbar), de = dn.dot(ds);
      g += w * e * de;
      h += w * (de * de - e * n.dot(ds));
      curvature += w * de * de;
    }
    double step = h > 0.0 ? -g / h : (g > 0.0 ? -0.05 : 0.05);
    step = std::clamp(step, -0.2, 0.2);
    phi += step;
    if (std::abs(step) < 1e-9) break;
  }
  LineFit fit;
  fit.line.n = {std::cos(phi), std::sin(phi)};
  fit.line.c = fit.line.n.dot(sbar) + rbar;
  double sum = 0.0;
  for (const Ray& r : rays) sum += line_residual(fit.line, r) * line_residual(fit.line, r);
  fit.rms = std::sqrt(sum / double(rays.size()));
  // With weights 1 / tolerance^2 these are the 1-sigma errors for tolerance-sized noise.
  fit.sigma_angle = curvature > 0.0 ? 1.0 / std::sqrt(curvature) : std::numbers::pi;
  fit.sigma_offset = 1.0 / std::sqrt(wsum);  // at the weighted centroid of the sensors
  return fit;
}

PointFit fit_point(std::span<const Ray> rays, const Eigen::Vector2d& start, bool fit_radius, double radius) {
  Eigen::Vector3d x(start.x(), start.y(), radius);
  const int dims = fit_radius ? 3 : 2;
  Eigen::Matrix3d normal = Eigen::Matrix3d::Identity();
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (const Ray& r : rays) {
      const double w = 1.0 / (r.tolerance * r.tolerance);
      const Eigen::Vector2d d = x.head<2>() - r.s;
      const double norm = std::max(d.norm(), 1e-9);
      const Eigen::Vector3d j(d.x() / norm, d.y() / norm, -1.0);
      const double e = norm - x.z() - r.range;
      jtj += w * j * j.transpose();
      jtr += w * j * e;
    }
    normal = jtj;
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    if (fit_radius) {
      step = -(jtj + 1e-9 * Eigen::Matrix3d::Identity()).ldlt().solve(jtr);
    } else {
      step.head<2>() = -(jtj.topLeftCorner<2, 2>() + 1e-9 * Eigen::Matrix2d::Identity()).ldlt().solve(jtr.head<2>());
    }
    if (!step.allFinite()) break;
    if (step.head<2>().norm() > 0.5) step *= 0.5 / step.head<2>().norm();
    x += step;
    if (step.norm() < 1e-9) break;
  }
  PointFit fit;
  fit.p = x.head<2>();
  fit.radius = x.z();
  double sum = 0.0;
  for (const Ray& r : rays) sum += std::pow(point_residual(fit.p, r, fit.radius), 2);
  fit.rms = std::sqrt(sum / double(rays.size()));
  // (J^T W J)^-1: with weights 1 / tolerance^2, the 1-sigma covariance for tolerance-sized noise.
  if (dims == 3) {
    fit.covariance = (normal + 1e-12 * Eigen::Matrix3d::Identity()).inverse().topLeftCorner<2, 2>();
  } else {
    fit.covariance = (normal.topLeftCorner<2, 2>() + 1e-12 * Eigen::Matrix2d::Identity()).inverse();
  }
  return fit;
}

}  // namespace echoloc::fusion
