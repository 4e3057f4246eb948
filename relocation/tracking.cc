#include "relocation/tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include <Eigen/Dense>

#include "geometry/distances.h"
#include "geometry/errors.h"
#include "geometry/sonar_model.h"
#include "relocation/refine.h"

namespace echoloc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

int index(TargetType t) { return static_cast<int>(t); }

// d (sensor position) / d theta for a sensor mounted at s on a robot at heading theta.
Eigen::Vector2d lever(const Eigen::Vector2d& s, double theta) {
  const double c = std::cos(theta), sn = std::sin(theta);
  return {-sn * s.x() - c * s.y(), c * s.x() - sn * s.y()};
}

// A target a sensor can hear at a pose: its predicted range and the range's Jacobian.
struct Heard {
  int target = -1;
  TargetType type = TargetType::Plane;
  double range = 0;
  bool in_cone = false;  // within its type's own cone, not only the widened one
  Eigen::RowVector3d H = Eigen::RowVector3d::Zero();
  double off = 0;  // the sensor axis less the bearing of the reflection point, wrapped
  Eigen::RowVector3d Hb = Eigen::RowVector3d::Zero();  // d off / d (x, y, theta)
};

// The targets the sensor mounted at `mount` hears from the robot pose `robot`: on their
// reflecting side, within their type's cone widened by `widen` radians, in range, not
// occluded. Nearest first.
void audible(const Scene& scene, const Pose2& robot, const Pose2& mount, const BeamModel& model, double widen,
             double reach, std::vector<int>& near, std::vector<Heard>& out) {
  out.clear();
  const Pose2 sensor = robot.compose(mount);
  const Eigen::Vector2d s = sensor.translation();
  double widest = 0;
  for (double c : model.cone) widest = std::max(widest, c);
  const double half = std::min(0.5 * widest * kDeg + widen, kPi);
  near.clear();
  scene.query(sector_box(s, 0.0, reach, sensor.theta - half, sensor.theta + half), near);
  const Eigen::Vector2d dtheta = lever(mount.translation(), robot.theta);
  for (int t : near) {
    const Target& target = scene.targets()[t];
    const Prediction p = target_geometry(s, target);
    if (!p.visible() || p.range > reach || p.range < model.min_range) continue;
    if (target.type == TargetType::Edge && p.range > model.edge_max_range) continue;
    const double off = std::abs(wrap_angle(sensor.theta - p.theta_t)), half_cone = 0.5 * model.cone_rad(target.type);
    if (off > half_cone + widen) continue;
    if (scene.occluded(s, p.point, t)) continue;
    const ResidualTarget r = residual_target(target, s);
    Eigen::Vector2d g = r.n;
    Heard h;
    h.Hb << 0.0, 0.0, 1.0;  // a plane's bearing is its normal's, wherever the sensor is
    if (!r.plane) {
      const Eigen::Vector2d d = s - r.q;
      const double n = d.norm();
      if (!(n > 1e-9)) continue;
      g = d / n;
      // theta_t = atan2(q - s), d = s - q: d theta_t / d s = (-d.y, d.x) / |d|^2.
      const Eigen::Vector2d dt(-d.y() / (n * n), d.x() / (n * n));
      h.Hb << -dt.x(), -dt.y(), 1.0 - dt.dot(dtheta);
    }
    h.target = t;
    h.type = target.type;
    h.range = p.range;
    h.in_cone = off <= half_cone;
    h.off = wrap_angle(sensor.theta - p.theta_t);
    h.H << g.x(), g.y(), g.dot(dtheta);
    out.push_back(h);
  }
  std::sort(out.begin(), out.end(), [](const Heard& a, const Heard& b) { return a.range < b.range; });
}

double sigma2(const BeamModel& m, double z) {
  const double s = m.range_sigma + m.range_sigma_per_metre * z;
  return s * s + m.map_sigma * m.map_sigma;
}

// Whether z is an echo within the sonar's limits.
bool echo_in_limits(double z, const BeamModel& m) { return std::isfinite(z) && z >= m.min_range && z <= m.max_range; }

// Step 3 for one return of range z: the heard target with the smallest normalised innovation
// nu^2 / S, S = H P H^T + sigma(z)^2, within the gate (none: nothing explains it).
struct Gated {
  const Heard* heard = nullptr;
  double m = 0, S = 0;
};
Gated best_gated(const std::vector<Heard>& heard, const Eigen::Matrix3d& P, double z, const BeamModel& model) {
  Gated best;
  best.m = model.gate;
  for (const Heard& h : heard) {
    const double S = h.H * P * h.H.transpose() + sigma2(model, z);
    const double nu = z - h.range, m = nu * nu / S;
    if (m <= best.m) best = {&h, m, S};
  }
  return best;
}

// The pose difference a - b with the angle wrapped.
Eigen::Vector3d minus(const Pose2& a, const Pose2& b) { return {a.x - b.x, a.y - b.y, wrap_angle(a.theta - b.theta)}; }

}  // namespace

double BeamModel::cone_rad(TargetType t) const { return cone[index(t)] * kDeg; }

void BeamModel::use(const SensorModel& sensor, bool with_detection) {
  for (int t = 0; t < 4; ++t) {
    cone[t] = sensor.types[t].cone / kDeg;
    if (with_detection) detection[t] = sensor.types[t].detection;
  }
  range_sigma = sensor.sigma0;
  range_sigma_per_metre = sensor.sigma_per_metre;
}

void BeamModel::validate() const {
  for (int t = 0; t < 4; ++t) {
    const std::string name = to_string(static_cast<TargetType>(t));
    if (!(cone[t] > 0.0 && cone[t] < 180.0)) throw ConfigError("track: the " + name + " cone must be in (0, 180) deg");
    if (!(detection[t] >= 0.0 && detection[t] < 1.0))
      throw ConfigError("track: the " + name + " detection probability must be in [0, 1)");
  }
  if (!(range_sigma >= 0.0 && range_sigma_per_metre >= 0.0 && map_sigma >= 0.0) ||
      !(range_sigma + range_sigma_per_metre + map_sigma > 0.0))
    throw ConfigError("track: range noise must be >= 0 and not all zero");
  if (!(clutter > 0.0 && clutter < 1.0)) throw ConfigError("track: the clutter share must be in (0, 1)");
  if (!(gate > 0.0)) throw ConfigError("track: the gate must be > 0");
  if (!(max_range > min_range && min_range >= 0.0 && std::isfinite(max_range)))
    throw ConfigError("track: range limits must satisfy 0 <= min < max");
  if (!(edge_max_range > 0.0)) throw ConfigError("track: edge_max_range must be > 0");
}

PoseBelief predict(const PoseBelief& belief, const Pose2& delta, const OdometryConfig& o) {
  PoseBelief out;
  out.pose = belief.pose.compose(delta);
  const double c = std::cos(belief.pose.theta), s = std::sin(belief.pose.theta);
  const Eigen::Vector2d w(c * delta.x - s * delta.y, s * delta.x + c * delta.y);  // the step, world frame
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -w.y();
  F(1, 2) = w.x();
  // The odometry model's variance for this step, in the earlier robot frame: along and across
  // the direction of travel, and of the heading (data/odometry.h). The systematic errors
  // (scale, curvature) enter as their effect over the step.
  const double d = std::hypot(delta.x, delta.y), a = std::abs(wrap_angle(delta.theta));
  const double h2 = o.heading_sigma_per_metre * o.heading_sigma_per_metre * d +
                    o.rotation_sigma * o.rotation_sigma * a + std::pow(o.curvature_bias * d, 2) +
                    std::pow(o.rotation_scale * a, 2);
  const double along = o.translation_sigma * o.translation_sigma * d + std::pow(o.translation_scale * d, 2);
  const double across = h2 * d * d / 3.0;  // a heading error spread over the step bends it sideways
  const double floor = 1e-8;
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  if (d > 1e-9) R << delta.x / d, -delta.y / d, delta.y / d, delta.x / d;
  const Eigen::Matrix2d Qxy = R * Eigen::Vector2d(along + floor, across + floor).asDiagonal() * R.transpose();
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G.topLeftCorner<2, 2>() << c, -s, s, c;
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  Q.topLeftCorner<2, 2>() = Qxy;
  Q(2, 2) = h2 + floor;
  out.cov = F * belief.cov * F.transpose() + G * Q * G.transpose();
  return out;
}

FrameUpdate update(const Scene& scene, const PoseBelief& predicted, const FrameReturns& frame, const BeamModel& model) {
  FrameUpdate u;
  u.posterior = predicted;
  const double clutter_density = model.clutter / (model.max_range - model.min_range);
  const double log_clutter = std::log(clutter_density);
  const double sigma_theta = std::sqrt(std::max(predicted.cov(2, 2), 0.0));
  const double widen = std::min(2.0 * sigma_theta, 0.5 * kPi);
  std::vector<int> near;
  std::vector<Heard> heard;

  // Step 3 at the predicted pose: each return's best gated target, and the beam model.
  const Eigen::Matrix3d& P = predicted.cov;
  for (std::size_t i = 0; i < frame.sensors.size(); ++i) {
    const double z = frame.ranges[i];
    const bool echo = echo_in_limits(z, model);
    const double reach = echo ? std::min(model.max_range, z + 1.0) : model.max_range;
    audible(scene, predicted.pose, frame.sensors[i], model, widen, reach, near, heard);
    // The first target the sensor's own cone (not widened) should hear: a miss if nothing or
    // something beyond it came back.
    const Heard* first = nullptr;
    for (const Heard& h : heard)
      if (h.in_cone) {
        first = &h;
        break;
      }
    if (first) {
      // What this sensor adds over "all clutter" if the pose is right, in expectation: a hit on
      // its first target with the type's detection probability (E[nu^2 / S] = 1), else a miss.
      const double pd = model.detection[index(first->type)];
      const double S = first->H * P * first->H.transpose() + sigma2(model, first->range);
      const double hit =
          std::log((1.0 - model.clutter) * pd * std::exp(-0.5) / std::sqrt(2.0 * kPi * S) + clutter_density) -
          log_clutter;
      const double miss = std::log(1.0 - pd);
      u.expected_fit += pd * hit + (1.0 - pd) * miss;
      u.expected_fit_var += pd * (1.0 - pd) * (hit - miss) * (hit - miss);
    }
    if (!echo) {
      if (first) u.log_likelihood += std::log(1.0 - model.detection[index(first->type)]);
      continue;
    }
    ++u.returns;
    u.log_null += log_clutter;
    const Gated gated = best_gated(heard, P, z, model);
    const Heard* best = gated.heard;
    if (first && (!best || first->range < best->range)) {
      const double S = first->H * P * first->H.transpose() + sigma2(model, z);
      if (z - first->range > 3.0 * std::sqrt(S))
        u.log_likelihood += std::log(1.0 - model.detection[index(first->type)]);
    }
    if (!best) {
      u.log_likelihood += log_clutter;
      continue;
    }
    const double hit = (1.0 - model.clutter) * model.detection[index(best->type)] * std::exp(-0.5 * gated.m) /
                       std::sqrt(2.0 * kPi * gated.S);
    u.log_likelihood += std::log(hit + clutter_density);
    ++u.matched;
  }
  if (u.matched == 0) return u;

  // Step 4: least squares against the prediction, matches redone at the refined pose.
  const Eigen::Matrix3d info_prior = P.inverse();
  Pose2 x = predicted.pose;
  Eigen::Matrix3d cov = P;
  for (int round = 0; round < 3; ++round) {
    Eigen::Matrix3d A = info_prior;
    Eigen::Vector3d g = info_prior * -minus(x, predicted.pose);
    int used = 0;
    struct Shared {
      Eigen::Vector3d a = Eigen::Vector3d::Zero();
      double b = 0, c = 0;
    };
    std::map<int, Shared> shared;
    for (std::size_t i = 0; i < frame.sensors.size(); ++i) {
      const double z = frame.ranges[i];
      if (!echo_in_limits(z, model)) continue;
      audible(scene, x, frame.sensors[i], model, widen, std::min(model.max_range, z + 1.0), near, heard);
      const Heard* best = best_gated(heard, cov, z, model).heard;
      if (!best) continue;
      // The return's own noise (at least 0.1 mm: a noise-free model's returns still share the
      // map's error, below).
      const double sr = std::max(model.range_sigma + model.range_sigma_per_metre * z, 1e-4);
      const double w = 1.0 / (sr * sr);
      A += best->H.transpose() * best->H * w;
      g += best->H.transpose() * (z - best->range) * w;
      Shared& t = shared[best->target];
      t.a += w * best->H.transpose();
      t.b += w * (z - best->range);
      t.c += w;
      // The bearing: the sensor heard the target somewhere in its cone, uniformly, so its axis
      // points at it with the spread of a uniform variable over the cone (the thesis's mean
      // bearing, relocation/refine.h): sigma_b = cone / sqrt(12).
      const double sb = model.cone_rad(best->type) / std::sqrt(12.0), wb = 1.0 / (sb * sb);
      A += best->Hb.transpose() * best->Hb * wb;
      g -= best->Hb.transpose() * best->off * wb;
      ++used;
    }
    // Returns from one target share its map error: R = diag(sigma_i^2) + sigma_m^2 1 1^T, whose
    // inverse (Sherman-Morrison) takes sigma_m^2 / (1 + sigma_m^2 sum w) a a^T back per target.
    const double m2 = model.map_sigma * model.map_sigma;
    for (const auto& [target, t] : shared) {
      const double k = m2 / (1.0 + m2 * t.c);
      A -= k * t.a * t.a.transpose();
      g -= k * t.a * t.b;
    }
    const Eigen::Matrix3d next = A.inverse();
    const Eigen::Vector3d step = next * g;
    if (!step.allFinite() || !next.allFinite()) break;
    x = {x.x + step.x(), x.y + step.y(), wrap_angle(x.theta + step.z())};
    cov = next;
    if (used == 0 || (step.head<2>().norm() < 1e-4 && std::abs(step.z()) < 1e-4)) break;
  }
  u.posterior.pose = x;
  u.posterior.cov = 0.5 * (cov + cov.transpose());
  return u;
}

}  // namespace echoloc
