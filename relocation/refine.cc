#include "relocation/refine.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "relocation/stacked_cost.h"

namespace echoloc {

ResidualTarget residual_target(const Target& t, const Eigen::Vector2d& p) {
  ResidualTarget r;
  if (t.type == TargetType::Plane) {
    const Eigen::Vector2d dir = (t.b - t.a).normalized();
    r.n = Eigen::Vector2d(-dir.y(), dir.x());
    if (r.n.dot(p - t.a) < 0.0) r.n = -r.n;
    r.c = r.n.dot(t.a);
    return r;
  }
  r.plane = false;
  r.q = t.a;
  r.radius = t.type == TargetType::Cylinder ? t.radius : 0.0;
  return r;
}

template <class T>
bool RangeCost::operator()(const PoseAt<T>& pose, T* residual) const {
  using std::sqrt;
  T p[2];
  pose.apply(e_.s, p);  // the sensor
  T predicted;
  if (t_.plane) {
    predicted = t_.n.x() * p[0] + t_.n.y() * p[1] - t_.c;
  } else {
    const T dx = p[0] - t_.q.x(), dy = p[1] - t_.q.y();
    predicted = sqrt(dx * dx + dy * dy) - t_.radius;
  }
  residual[0] = (e_.range - predicted) / sigma_;
  return true;
}

BearingCost::BearingCost(const Echo& e, const ResidualTarget& t, double beta, double bearing_sigma, double cone_sigma)
    : e_(e),
      t_(t),
      half_(0.5 * beta),
      bearing_sigma_(bearing_sigma),
      cone_sigma_(cone_sigma),
      plane_bearing_(t.plane ? std::atan2(-t.n.y(), -t.n.x()) : 0.0) {}

template <class T>
bool BearingCost::operator()(const PoseAt<T>& pose, T* residual) const {
  using std::atan2;
  T p[2];
  pose.apply(e_.s, p);  // the sensor
  const T theta_t = t_.plane ? T(plane_bearing_) : atan2(t_.q.y() - p[1], t_.q.x() - p[0]);
  const T off = wrapped(pose.theta + e_.heading - theta_t);
  const T excess = (off < T(0) ? -off : off) - half_;
  residual[0] = off / bearing_sigma_;
  residual[1] = excess > T(0) ? excess / cone_sigma_ : T(0);
  return true;
}

Refined refine_pose(const Scene& scene, std::span<const Echo> echoes, const std::vector<Match>& matches,
                    const Pose2& start, const RelocationConfig& config) {
  if (matches.empty()) return {{start.x, start.y, wrap_angle(start.theta)}, 0.0};
  double pose[3] = {start.x, start.y, start.theta};
  std::vector<std::pair<const Echo*, ResidualTarget>> terms;
  std::vector<RangeCost> ranges;
  std::vector<BearingCost> bearings;
  const std::vector<const Echo*> by_observation = echoes_by_observation(echoes);
  for (const Match& m : matches) {
    const Echo* e = by_observation[m.observation];
    const ResidualTarget t = residual_target(scene.targets()[m.target], start.transform(e->s));
    terms.emplace_back(e, t);
    // The sensor's range sigma and the odometry's offset of a carried return (config.h).
    ranges.emplace_back(*e, t, std::hypot(config.range_sigma + config.range_sigma_per_metre * e->range, e->carried));
    bearings.emplace_back(*e, t, config.beta, config.bearing_sigma, config.angle_sigma);
  }
  std::unique_ptr<ceres::LossFunction> loss;
  if (config.loss == RobustLoss::Huber) loss = std::make_unique<ceres::HuberLoss>(config.loss_scale);
  if (config.loss == RobustLoss::Cauchy) loss = std::make_unique<ceres::CauchyLoss>(config.loss_scale);
  // The terms of all matches as two stacked blocks, the loss on the ranges
  // (relocation/stacked_cost.h).
  PoseProblem problem;
  problem.add<RangeCost, 1>(std::move(ranges), loss.get());
  problem.add<BearingCost, 2>(std::move(bearings), nullptr);
  problem.solve(pose, 20);  // false: no finite solution, the start is kept

  Refined out{{pose[0], pose[1], wrap_angle(pose[2])}, 0.0};
  double sum = 0.0;
  for (const auto& [e, t] : terms) {
    double r = 0.0;
    RangeCost(*e, t, 1.0)(pose, &r);
    sum += r * r;
  }
  out.rms = terms.empty() ? 0.0 : std::sqrt(sum / terms.size());
  return out;
}

}  // namespace echoloc

namespace echoloc {
// For plain evaluation and the stacked costs of other translation units (tests).
template bool RangeCost::operator()<double>(const PoseAt<double>&, double*) const;
template bool BearingCost::operator()<double>(const PoseAt<double>&, double*) const;
template bool RangeCost::operator()<ceres::Jet<double, 3>>(const PoseAt<ceres::Jet<double, 3>>&,
                                                           ceres::Jet<double, 3>*) const;
template bool BearingCost::operator()<ceres::Jet<double, 3>>(const PoseAt<ceres::Jet<double, 3>>&,
                                                             ceres::Jet<double, 3>*) const;
}  // namespace echoloc
