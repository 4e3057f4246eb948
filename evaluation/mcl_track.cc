#include "evaluation/mcl_track.h"

#include <cmath>
#include <random>

#include <Eigen/Core>

#include "baselines/mcl/cluster.h"

namespace echoloc {
namespace {

// The weight of the particles within the false-lock bound of `pose` and their spread about it.
struct Around {
  double share = 0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
};
Around around(const Pose2& pose, std::span<const Pose2> particles, std::span<const double> weights,
              const TrackScoreConfig& bound) {
  Around a;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const Eigen::Vector3d d(particles[i].x - pose.x, particles[i].y - pose.y,
                            wrap_angle(particles[i].theta - pose.theta));
    if (d.head<2>().norm() > bound.false_xy || std::abs(d.z()) > bound.false_theta) continue;
    a.share += weights[i];
    mean += weights[i] * d;
    second += weights[i] * d * d.transpose();
  }
  if (a.share > 0.0) {
    mean /= a.share;
    a.cov = second / a.share - mean * mean.transpose();
  }
  return a;
}

}  // namespace

TrackResult track_with_mcl(const MonteCarloLocalizer& mcl, const SonarLog& log, int first, int last) {
  const TrackConfig tracker;  // its sure-pose bound
  const TrackScoreConfig bound;
  TrackResult out;
  std::mt19937_64 rng(mcl.config().seed ^ 0x6d636c747261636bULL);  // the clusters' own stream
  const auto frame = [&](int k, std::span<const Pose2> particles, std::span<const double> weights) {
    const std::vector<Solution> clusters =
        particle_clusters(mcl.map(), particles, weights, log.sensors, log.frames[k].ranges, mcl.config(), rng);
    TrackFrame f;
    f.frame = k;
    f.t = log.frames[k].t;
    f.hypotheses = static_cast<int>(clusters.size());
    if (!clusters.empty()) {
      f.pose = clusters.front().pose;
      const Around a = around(*f.pose, particles, weights, bound);
      f.status = a.share > 0.5 && tracker.sure(a.cov) ? TrackStatus::Locked : TrackStatus::Ambiguous;
      if (f.status == TrackStatus::Locked) f.sigma = a.cov.diagonal().cwiseMax(0.0).cwiseSqrt();
    }
    out.frames.push_back(f);
  };
  mcl.localize(log, first, last, frame);
  for (const TrackFrame& f : out.frames)  // no smoothing: the online answer is the answer
    if (f.status == TrackStatus::Locked) {
      out.stats.online_first_lock = f.frame;
      break;
    }
  return out;
}

}  // namespace echoloc
