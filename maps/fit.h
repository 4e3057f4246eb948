#pragma once
// Least-squares fits of laser points, for map extraction (maps/extract.h) and the pseudo-sonar
// (data/pseudo_sonar.h).
//
// Lines are total least squares fits (orthogonal regression): the line through the centroid
// along the principal axis of the scatter matrix S = sum (p - mean)(p - mean)^T. For
// S = [[a, b], [b, c]] the axis makes the angle 0.5 atan2(2b, a - c) with x, and the smallest
// eigenvalue (a + c) / 2 - sqrt(((a - c) / 2)^2 + b^2) is the sum of squared perpendicular
// distances to the line. Moments merge exactly (Chan, Golub and LeVeque's pairwise update), so
// pieces of one wall seen from many scans refit as one without keeping their points.
//
// Circles are fitted algebraically (Kasa: x^2 + y^2 + D x + E y + F = 0 by linear least squares)
// and refined geometrically by Gauss-Newton on the residuals |p - c| - r.
#include <optional>
#include <span>

#include <Eigen/Core>

namespace echoloc {

struct Moments {
  double n = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();

  void add(const Eigen::Vector2d& p);
  void merge(const Moments& other);
  // Unit direction of the fitted line (any sign); x axis for fewer than two distinct points.
  Eigen::Vector2d direction() const;
  // Mean squared perpendicular distance of the points to the fitted line.
  double mse() const;
};

Moments moments_of(std::span<const Eigen::Vector2d> points);

// The foot of p on the line through `origin` along unit `direction`.
Eigen::Vector2d project_on_line(const Eigen::Vector2d& p, const Eigen::Vector2d& origin,
                                const Eigen::Vector2d& direction);
// Perpendicular distance from p to that line.
double line_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& origin, const Eigen::Vector2d& direction);

struct CircleFit {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double rms = 0.0;  // of the residuals |p - centre| - radius
};

// Nullopt for fewer than three points or (nearly) collinear points.
std::optional<CircleFit> fit_circle(std::span<const Eigen::Vector2d> points);

}  // namespace echoloc
