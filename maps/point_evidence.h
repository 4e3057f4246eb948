#pragma once
// Where single scans saw point features (corners, edges, the free ends of surfaces), gathered
// over many scans for map extraction (maps/extract.h): each observation joins the nearest
// cluster whose running mean lies within `radius`, or starts one; a cluster counts the distinct
// scans that saw it, so what is seen again and again (structure) stands out from what is not
// (people, noise).
#include <algorithm>
#include <vector>

#include <Eigen/Core>

#include "maps/segment_grid.h"

namespace echoloc {

class PointEvidence {
 public:
  struct Cluster {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int observations = 0;
    std::vector<int> scans;  // distinct, in the order seen
  };

  explicit PointEvidence(double radius) : radius_(radius), grid_(1.0) {}

  void add(const Eigen::Vector2d& p, int scan) {
    int best = -1;
    double best_d = radius_;
    grid_.visit(Eigen::AlignedBox2d(p, p), [&](int k) {
      const double d = (clusters_[k].mean - p).norm();
      if (d <= best_d) best_d = d, best = k;
    });
    if (best < 0) {
      best = static_cast<int>(clusters_.size());
      clusters_.push_back({});
      grid_.insert_box(best, Eigen::AlignedBox2d(p, p));
    }
    Cluster& c = clusters_[best];
    c.mean = (c.mean * c.observations + p) / (c.observations + 1);
    ++c.observations;
    if (c.scans.empty() || c.scans.back() != scan) c.scans.push_back(scan);
  }

  // The most scans any cluster within `radius` of p was seen in (0 if none).
  int scans_near(const Eigen::Vector2d& p) const {
    int most = 0;
    grid_.visit(Eigen::AlignedBox2d(p, p), [&](int k) {
      if ((clusters_[k].mean - p).norm() <= radius_) most = std::max(most, int(clusters_[k].scans.size()));
    });
    return most;
  }

  const std::vector<Cluster>& clusters() const { return clusters_; }

 private:
  double radius_;
  SegmentGrid grid_;
  std::vector<Cluster> clusters_;
};

}  // namespace echoloc
