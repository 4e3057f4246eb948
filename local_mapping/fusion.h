#pragma once
// Fusion of sonar returns from several vantage points into features (Leonard and
// Durrant-Whyte's regions of constant depth; Cheng's thesis, future work): a return is a
// range circle about its sensor, restricted to the sensor's visibility cone.
//
//   plane:    the common tangent of the range circles   c - n . s_k = R_k   (|n| = 1)
//   point:    their common point                        |p - s_k|    = R_k
//   cylinder: a common circle of radius r               |p - s_k|    = R_k + r
//
// with each target also inside each sensor's cone: the wall normal n, or the direction
// p - s_k, within beta/2 of the sensor axis (Eq. 3.2). Two returns give up to two tangents
// and two intersections (hypotheses); the least-squares fits below refine a hypothesis over
// all the returns that agree with it. Which of the models the returns agree on classifies the
// target: returns from sensors moving along a wall share a tangent but no common point; the
// circles of a corner approached from several places meet in one point but share no tangent.
#include <span>

#include <Eigen/Core>

namespace echoloc::fusion {

// One return as fusion sees it: sensor position s, unit axis u, range R, tolerance on R.
struct Ray {
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  Eigen::Vector2d u = Eigen::Vector2d::UnitX();
  double range = 0.0;
  double tolerance = 0.05;
};

// A line { x : n . x = c }, n the unit normal pointing from the sensors to the wall.
struct Line {
  Eigen::Vector2d n = Eigen::Vector2d::UnitX();
  double c = 0.0;
};

// The model's predicted range minus the measured one; and whether the target is in the cone
// (cos_half = cos(beta / 2)).
inline double line_residual(const Line& l, const Ray& r) { return (l.c - l.n.dot(r.s)) - r.range; }
inline double point_residual(const Eigen::Vector2d& p, const Ray& r, double radius = 0.0) {
  return (p - r.s).norm() - radius - r.range;
}
inline bool line_in_cone(const Line& l, const Ray& r, double cos_half) { return l.n.dot(r.u) >= cos_half; }
inline bool point_in_cone(const Eigen::Vector2d& p, const Ray& r, double cos_half) {
  const Eigen::Vector2d d = p - r.s;
  return d.dot(r.u) >= cos_half * d.norm();
}

// Agreement: within the ray's tolerance and inside its cone.
inline bool agrees(const Line& l, const Ray& r, double cos_half) {
  return std::abs(line_residual(l, r)) <= r.tolerance && line_in_cone(l, r, cos_half);
}
inline bool agrees(const Eigen::Vector2d& p, const Ray& r, double cos_half, double radius = 0.0) {
  return std::abs(point_residual(p, r, radius)) <= r.tolerance && point_in_cone(p, r, cos_half);
}

// The common tangents of two range circles with both sensors on the same side (n . (s_a - s_b)
// = R_b - R_a): 0 or 2 lines. Returns how many were written to out.
int common_tangents(const Ray& a, const Ray& b, Line out[2]);
// The intersections of two range circles: 0, 1 or 2 points.
int common_points(const Ray& a, const Ray& b, Eigen::Vector2d out[2]);

// A fit: the model and the root-mean-square range residual over the rays.
struct LineFit {
  Line line;
  double rms = 0.0;
  double sigma_angle = 0.0, sigma_offset = 0.0;  // 1-sigma of the normal's angle and of c
};
struct PointFit {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double rms = 0.0;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // of p
};

// Least squares of the plane model over the rays (weights 1 / tolerance^2), from `start`:
// for a normal angle phi, c is the weighted mean of n . s_k + R_k, which leaves a smooth
// function of phi minimised by Newton steps.
LineFit fit_line(std::span<const Ray> rays, const Line& start);
// Gauss-Newton on the point (or, with fit_radius, cylinder) model from `start`.
PointFit fit_point(std::span<const Ray> rays, const Eigen::Vector2d& start, bool fit_radius = false,
                   double radius = 0.0);

// The specular point of a ray on a line (the foot of the perpendicular from the sensor).
inline Eigen::Vector2d foot(const Line& l, const Eigen::Vector2d& s) { return s + (l.c - l.n.dot(s)) * l.n; }

}  // namespace echoloc::fusion
