#include "data/pseudo_sonar.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "data/laser_points.h"
#include "data/simulator.h"
#include "geometry/errors.h"
#include "geometry/sonar_model.h"

namespace echoloc {
namespace {

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

// The nearest echo so far for one sensor.
class Nearest {
 public:
  Nearest(const Pose2& sensor, const PseudoSonarConfig& c) : sensor_(sensor), c_(c) {}

  // The target at `point`, heard along the direction `towards` (the perpendicular, or the
  // line to a cylinder's centre), at `range`, by a cone `beta`, up to `max_range`.
  void offer(PseudoEchoKind kind, const Eigen::Vector2d& point, const Eigen::Vector2d& towards, double range,
             double beta, double max_range) {
    if (range < c_.min_range || range > max_range || (best_.kind != PseudoEchoKind::None && range >= best_.true_range))
      return;
    if (!in_cone(sensor_.theta, std::atan2(towards.y(), towards.x()), beta)) return;
    best_.kind = kind;
    best_.true_range = range;
    best_.point = point;
  }

  const PseudoEcho& best() const { return best_; }

 private:
  const Pose2& sensor_;
  const PseudoSonarConfig& c_;
  PseudoEcho best_;
};

// A cluster too sparse for a piece (a wall seen at grazing incidence leaves few, far apart
// points) that is still straight and min_length long: the ends' feet on its line.
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> straight_fragment(const ScanPoints& laser,
                                                                             const ScanCluster& cluster,
                                                                             const ScanLinesConfig& c) {
  const std::span<const Eigen::Vector2d> p(laser.points.data() + cluster.first, cluster.last - cluster.first + 1);
  if (p.size() < 2 || (p.back() - p.front()).norm() < c.min_length) return std::nullopt;
  const Moments m = moments_of(p);
  const Eigen::Vector2d d = m.direction();
  for (const Eigen::Vector2d& q : p)
    if (line_distance(q, m.mean, d) > c.split_tolerance) return std::nullopt;
  return std::pair{project_on_line(p.front(), m.mean, d), project_on_line(p.back(), m.mean, d)};
}

void hear(const ScanPoints& laser, const std::vector<ScanCluster>& clusters, const Pose2& sensor,
          const PseudoSonarConfig& c, Nearest& nearest) {
  const Eigen::Vector2d o = sensor.translation(), laser_origin = laser.origin(0);
  auto point_target = [&](PseudoEchoKind kind, const Eigen::Vector2d& p, double beta, double max_range) {
    nearest.offer(kind, p, p - o, (p - o).norm(), beta, max_range);
  };
  auto plane = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {  // the foot of the perpendicular
    const Eigen::Vector2d d = b - a;
    const double t = (o - a).dot(d) / d.squaredNorm();
    if (t < 0.0 || t > 1.0) return;
    if ((cross(d, o - a) > 0.0) != (cross(d, laser_origin - a) > 0.0)) return;
    const Eigen::Vector2d foot = a + t * d;
    nearest.offer(PseudoEchoKind::Plane, foot, foot - o, (foot - o).norm(), c.plane_beta, c.max_range);
  };
  for (const ScanCluster& cluster : clusters) {
    for (const LinePiece& piece : cluster.pieces) plane(piece.a, piece.b);
    for (const ScanVertex& v : cluster.vertices)
      v.concave ? point_target(PseudoEchoKind::Corner, v.point, c.corner_beta, c.max_range)
                : point_target(PseudoEchoKind::Edge, v.point, c.edge_beta, std::min(c.max_range, c.edge_max_range));
    if (!cluster.pieces.empty()) {  // free ends of surfaces are edges
      const double edge_range = std::min(c.max_range, c.edge_max_range);
      for (const auto& end : {cluster.free_first, cluster.free_last})
        if (end) point_target(PseudoEchoKind::Edge, *end, c.edge_beta, edge_range);
    } else if (cluster.circle) {
      const Eigen::Vector2d to_centre = cluster.circle->centre - o;
      const double r = to_centre.norm() - cluster.circle->radius;
      if (r > 0.0)
        nearest.offer(PseudoEchoKind::Cylinder, o + to_centre.normalized() * r, to_centre, r, c.cylinder_beta,
                      c.max_range);
    } else if (const auto fragment = straight_fragment(laser, cluster, c.scan)) {
      plane(fragment->first, fragment->second);
    } else if (cluster.last - cluster.first + 1 >= c.min_clutter_points &&
               (laser.points[cluster.last] - laser.points[cluster.first]).norm() <= c.clutter_max_size) {
      for (int i = cluster.first; i <= cluster.last; ++i)
        point_target(PseudoEchoKind::Clutter, laser.points[i], c.clutter_beta,
                     std::min(c.max_range, c.clutter_max_range));
    }
  }
}

}  // namespace

const char* to_string(PseudoEchoKind k) {
  switch (k) {
    case PseudoEchoKind::None:
      return "none";
    case PseudoEchoKind::Plane:
      return "plane";
    case PseudoEchoKind::Corner:
      return "corner";
    case PseudoEchoKind::Edge:
      return "edge";
    case PseudoEchoKind::Cylinder:
      return "cylinder";
    case PseudoEchoKind::Clutter:
      return "clutter";
  }
  return "?";
}

SensorModel PseudoSonarConfig::sensor_model() const {
  SensorModel m;
  m.response(TargetType::Plane) = {plane_beta, 1.0};
  m.response(TargetType::Corner) = {corner_beta, 1.0};
  m.response(TargetType::Edge) = {edge_beta, 1.0};
  m.response(TargetType::Cylinder) = {cylinder_beta, 1.0};
  m.sigma0 = std::max(range_sigma, 0.01);
  m.sigma_per_metre = range_sigma_per_metre;
  return m;
}

void PseudoSonarConfig::validate() const {
  scan.validate();
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw ConfigError("pseudo-sonar: " + what);
  };
  for (double b : {plane_beta, corner_beta, edge_beta, cylinder_beta, clutter_beta, view_beta})
    require(b > 0.0 && b < std::numbers::pi, "cone widths must be in (0, 180) degrees");
  require(min_range >= 0.0 && max_range > min_range, "0 <= min_range < max_range required");
  require(edge_max_range > 0.0 && clutter_max_range > 0.0, "edge_max_range and clutter_max_range must be > 0");
  require(min_clutter_points >= 1 && clutter_max_size >= 0.0,
          "min_clutter_points >= 1 and clutter_max_size >= 0 required");
  require(laser_max_range > 0.0, "laser_max_range must be > 0");
  require(range_sigma >= 0.0 && range_sigma_per_metre >= 0.0, "range noise must be >= 0");
}

std::vector<PseudoEcho> pseudo_echoes(const ScanPoints& laser, std::span<const Pose2> sensors,
                                      const PseudoSonarConfig& c, std::mt19937_64& rng) {
  c.validate();
  const std::vector<ScanCluster> clusters = segment_scan(laser, c.scan);
  std::vector<PseudoEcho> out;
  for (const Pose2& sensor : sensors) {
    const Variates v{rng()};  // exactly one draw per sensor
    Nearest nearest(sensor, c);
    hear(laser, clusters, sensor, c, nearest);
    PseudoEcho& echo = out.emplace_back();
    echo.kind = nearest.best().kind;
    echo.true_range = nearest.best().true_range;
    echo.point = nearest.best().point;
    if (echo.kind != PseudoEchoKind::None) {
      const double sigma = c.range_sigma + c.range_sigma_per_metre * echo.true_range;
      echo.range = std::clamp(echo.true_range + sigma * v.normal(0), c.min_range, c.max_range);
    }
  }
  return out;
}

std::vector<int> sensors_in_view(std::span<const Pose2> ring, double fov_from, double fov_to,
                                 const PseudoSonarConfig& c) {
  const double half = 0.5 * c.view_beta;
  std::vector<int> out;
  for (int i = 0; i < int(ring.size()); ++i) {
    const double a = wrap_angle(ring[i].theta);
    if (a - half >= fov_from - 1e-9 && a + half <= fov_to + 1e-9) out.push_back(i);
  }
  return out;
}

SonarLog pseudo_sonar_log(const CarmenLog& carmen, std::span<const Pose2> ring, const PseudoSonarConfig& c,
                          const OdometryConfig& odometry, std::uint64_t seed, int every, int offset,
                          PseudoSonarCounts* counts) {
  c.validate();
  if (every < 1 || offset < 0) throw ConfigError("pseudo-sonar: every must be >= 1 and offset >= 0");
  std::vector<const LaserScan*> scans;
  for (std::size_t k = offset; k < carmen.scans.size(); k += every) scans.push_back(&carmen.scans[k]);
  if (scans.empty()) throw ConfigError("pseudo-sonar: offset " + std::to_string(offset) + " leaves no scan");
  const LaserScan& first = *scans.front();
  const double fov_to = first.start_angle + double(first.ranges.size() - 1) * first.angular_resolution;
  SonarLog log;
  for (int i : sensors_in_view(ring, first.start_angle, fov_to, c)) log.sensors.push_back(ring[i]);
  if (log.sensors.empty())
    throw ConfigError("pseudo-sonar: no sensor of the ring has its cone inside the laser's field of view");
  log.min_range = c.min_range;
  log.max_range = c.max_range;

  std::mt19937_64 rng(seed);
  std::vector<Pose2> truth;
  for (const LaserScan* s : scans) truth.push_back(s->pose);
  const std::vector<Pose2> odom = integrate_odometry(truth, odometry, rng);
  for (std::size_t k = 0; k < scans.size(); ++k) {
    Frame frame;
    frame.t = scans[k]->t;
    frame.odom = odom[k];
    frame.truth = truth[k];
    for (const PseudoEcho& e :
         pseudo_echoes(laser_points(*scans[k], Pose2{}, 0.0, c.laser_max_range), log.sensors, c, rng)) {
      frame.ranges.push_back(e.range);
      if (counts) ++counts->by_kind[static_cast<std::size_t>(e.kind)];
    }
    log.frames.push_back(std::move(frame));
  }
  return log;
}

}  // namespace echoloc
