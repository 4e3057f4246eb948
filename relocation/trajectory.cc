#include "relocation/trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <utility>

#include <ceres/ceres.h>

#include "relocation/hypothesis.h"
#include "relocation/matching.h"
#include "relocation/pose_at.h"
#include "relocation/refine.h"
#include "relocation/stacked_cost.h"

namespace echoloc {

LinkSigma trajectory_link_sigma(const OdometryConfig& o, double metres, double radians, double segment) {
  const double d = std::max(0.0, metres), a = std::abs(radians), D = std::max(d, segment);
  const double st = o.translation_sigma, sh = o.heading_sigma_per_metre;
  const double position = st * st * d + sh * sh * d * d * d / 3.0 + o.translation_scale * o.translation_scale * d * D;
  const double heading = sh * sh * d + o.curvature_bias * o.curvature_bias * d * D +
                         o.rotation_sigma * o.rotation_sigma * a + std::pow(o.rotation_scale * a, 2);
  // A floor keeps exact odometry (every sigma 0) a stiff factor rather than a division by zero.
  return {std::max(std::sqrt(position), 1e-4), std::max(std::sqrt(heading), 1e-4)};
}

template <class T>
bool OdometryFactor::operator()(const T* xj, const T* xk, T* r) const {
  using std::cos, std::sin;
  const T cj = cos(xj[2]), sj = sin(xj[2]), ck = cos(xk[2]), sk = sin(xk[2]);
  // The keyframes' centres in the map: p = P + R(theta) c.
  const T pj[2] = {xj[0] + cj * cj_.x() - sj * cj_.y(), xj[1] + sj * cj_.x() + cj * cj_.y()};
  const T pk[2] = {xk[0] + ck * ck_.x() - sk * ck_.y(), xk[1] + sk * ck_.x() + ck * ck_.y()};
  const T dx = pk[0] - pj[0], dy = pk[1] - pj[1];
  r[0] = (cj * dx + sj * dy - T(ck_.x() - cj_.x())) / sigma_.position;
  r[1] = (-sj * dx + cj * dy - T(ck_.y() - cj_.y())) / sigma_.position;
  r[2] = wrapped(T(xk[2] - xj[2])) / sigma_.heading;
  return true;
}

template bool OdometryFactor::operator()<double>(const double*, const double*, double*) const;

namespace {

// A return's gate in the first matching, in sigmas of its carried offset: the rigid start may be
// that far off for it (three sigma, as r_e is about three of a 2-3 m range's).
constexpr double kFirstGateSigmas = 3.0;

struct Keyframe {
  std::vector<Echo> echoes;
  Eigen::Vector2d centre{0, 0};
  double travelled = 0.0;
  std::map<int, double> headings;  // sensor index -> its axis, for its first frame: turns between keyframes
  std::vector<Match> matches;
};

std::vector<std::pair<int, int>> pairs_of(std::vector<Match> matches) {
  std::vector<std::pair<int, int>> p;
  for (const Match& m : matches) p.emplace_back(m.observation, m.target);
  std::sort(p.begin(), p.end());
  return p;
}

}  // namespace

TrajectoryFit refine_trajectory(const Scene& scene, std::span<const Observation> observations, const Pose2& start,
                                const RelocationConfig& config, double spacing) {
  // Keyframes, the last first.
  std::map<long long, Keyframe> by_key;
  std::map<long long, int> counts;
  double segment = 0.0;
  for (const Observation& o : observations) {
    const long long key = static_cast<long long>(std::floor(std::max(0.0, o.travelled) / spacing));
    Keyframe& k = by_key[key];
    const int n = counts[key]++;
    k.centre += (o.sensor.translation() - k.centre) / (n + 1);
    k.travelled += (o.travelled - k.travelled) / (n + 1);
    segment = std::max(segment, o.travelled);
  }
  // Each keyframe's first frame (the most travelled): its sensor headings.
  std::map<long long, int> first_frame;
  for (const Observation& o : observations) {
    const long long key = static_cast<long long>(std::floor(std::max(0.0, o.travelled) / spacing));
    auto [it, fresh] = first_frame.emplace(key, o.frame);
    if (!fresh && o.frame < it->second) it->second = o.frame;
  }
  for (const Observation& o : observations) {
    const long long key = static_cast<long long>(std::floor(std::max(0.0, o.travelled) / spacing));
    if (o.frame == first_frame[key]) by_key[key].headings.emplace(o.sensor_index, o.sensor.theta);
  }
  // The first matching gates each return by the odometry it carried, kFirstGateSigmas of it:
  // the keyframes are then solved for, and the returns of each re-matched at its pose.
  std::vector<Echo> all = make_echoes(observations, config.min_range, config.max_range, &config.odometry,
                                      config.range_tolerance, kFirstGateSigmas);
  std::vector<Keyframe> keyframes;
  std::map<long long, int> slot;
  for (auto& [key, k] : by_key) {
    slot[key] = static_cast<int>(keyframes.size());
    keyframes.push_back(std::move(k));
  }
  for (const Echo& e : all) {
    const Observation& o = observations[e.observation];
    keyframes[slot[static_cast<long long>(std::floor(std::max(0.0, o.travelled) / spacing))]].echoes.push_back(e);
  }
  const std::vector<const Echo*> by_observation = echoes_by_observation(all);

  const std::size_t n = keyframes.size();
  std::vector<std::array<double, 3>> x(n, {start.x, start.y, start.theta});
  const Matcher matcher(scene, config);
  // After the first matching, a return's pose is its keyframe's own: only a keyframe's spacing of
  // odometry is left between its frames.
  const double settled = carried_sigma(config.odometry, spacing).position;
  const auto match = [&] {
    for (std::size_t j = 0; j < n; ++j) {
      HeadingInterval h{0.0, 0.0};  // each cone checked at the keyframe's heading
      keyframes[j].matches.clear();
      matcher.match_remaining(Pose2{x[j][0], x[j][1], x[j][2]}, keyframes[j].echoes, h, keyframes[j].matches, 0);
    }
  };
  const auto assignment = [&] {
    std::vector<Match> a;
    for (const Keyframe& k : keyframes) a.insert(a.end(), k.matches.begin(), k.matches.end());
    return a;
  };
  std::unique_ptr<ceres::LossFunction> loss;
  if (config.loss == RobustLoss::Huber) loss = std::make_unique<ceres::HuberLoss>(config.loss_scale);
  if (config.loss == RobustLoss::Cauchy) loss = std::make_unique<ceres::CauchyLoss>(config.loss_scale);

  match();
  std::vector<Match> matched = assignment();
  for (int round = 0; round < config.refine_rounds && !matched.empty(); ++round) {
    ceres::Problem::Options options;
    options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(options);
    for (std::size_t j = 0; j < n; ++j) {
      problem.AddParameterBlock(x[j].data(), 3);
      std::vector<RangeCost> ranges;
      std::vector<BearingCost> bearings;
      const Pose2 at{x[j][0], x[j][1], x[j][2]};
      for (const Match& m : keyframes[j].matches) {
        const Echo& e = *by_observation[m.observation];
        const ResidualTarget t = residual_target(scene.targets()[m.target], at.transform(e.s));
        ranges.emplace_back(e, t, config.range_sigma + config.range_sigma_per_metre * e.range);
        bearings.emplace_back(e, t, config.beta, config.bearing_sigma, config.angle_sigma);
      }
      if (!ranges.empty()) {
        problem.AddResidualBlock(new StackedCost<RangeCost, 1>(std::move(ranges), loss.get()), nullptr, x[j].data());
        problem.AddResidualBlock(new StackedCost<BearingCost, 2>(std::move(bearings), nullptr), nullptr, x[j].data());
      }
    }
    for (std::size_t j = 0; j + 1 < n; ++j) {
      const Keyframe &a = keyframes[j], &b = keyframes[j + 1];
      double turned = 0.0;
      for (const auto& [sensor, heading] : b.headings)
        if (const auto it = a.headings.find(sensor); it != a.headings.end()) {
          turned = wrap_angle(heading - it->second);
          break;
        }
      const LinkSigma sigma = trajectory_link_sigma(config.odometry, b.travelled - a.travelled, turned, segment);
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<OdometryFactor, 3, 3, 3>(new OdometryFactor(a.centre, b.centre, sigma)),
          nullptr, x[j].data(), x[j + 1].data());
    }
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    solver.max_num_iterations = 20;
    solver.num_threads = 1;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    const std::vector<std::array<double, 3>> before = x;
    ceres::Solve(solver, &problem, &summary);
    if (!std::all_of(x.begin(), x.end(),
                     [](const auto& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); })) {
      x = before;
      break;
    }
    for (Keyframe& k : keyframes)
      for (Echo& e : k.echoes)
        if (e.carried > 0.0) {
          e.carried = std::min(e.carried, settled);
          e.gate = std::hypot(config.range_tolerance, e.carried);
        }
    match();
    std::vector<Match> rematched = assignment();
    const bool same = pairs_of(rematched) == pairs_of(matched);
    matched = std::move(rematched);
    if (same) break;
  }

  TrajectoryFit fit;
  fit.pose = Pose2{x[0][0], x[0][1], wrap_angle(x[0][2])};
  for (std::size_t j = 0; j < n; ++j) {
    fit.keyframes.push_back(Pose2{x[j][0], x[j][1], wrap_angle(x[j][2])});
    fit.travelled.push_back(keyframes[j].travelled);
  }
  double sum = 0.0;
  for (std::size_t j = 0; j < n; ++j)
    for (const Match& m : keyframes[j].matches) {
      const Echo& e = *by_observation[m.observation];
      const ResidualTarget t = residual_target(scene.targets()[m.target], fit.keyframes[j].transform(e.s));
      double r = 0.0;
      RangeCost(e, t, 1.0)(x[j].data(), &r);
      sum += r * r;
    }
  fit.assignment = std::move(matched);
  fit.matches = static_cast<int>(fit.assignment.size());
  fit.rms = fit.matches > 0 ? std::sqrt(sum / fit.matches) : 0.0;
  return fit;
}

}  // namespace echoloc
