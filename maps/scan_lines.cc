#include "maps/scan_lines.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/errors.h"

namespace echoloc {
namespace {

using Points = std::span<const Eigen::Vector2d>;

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

// Step 1: does a new cluster start at point i + 1?
bool breaks(const ScanPoints& s, std::size_t i, const ScanLinesConfig& c) {
  if (s.gap_before(i + 1)) return true;
  const Eigen::Vector2d u = s.points[i] - s.origin(i), v = s.points[i + 1] - s.origin(i + 1);
  const double dphi = std::abs(std::atan2(cross(u, v), u.dot(v)));
  if (dphi >= c.break_angle) return true;
  const double limit = c.break_distance + u.norm() * std::sin(dphi) / std::sin(c.break_angle - dphi);
  return (s.points[i + 1] - s.points[i]).norm() > limit;
}

// Step 2, split: indices of the points where [i, j] is cut (iterative end-point fit).
void split(Points p, int i, int j, double tolerance, std::vector<int>& cuts) {
  if (j - i < 2) return;
  const Eigen::Vector2d chord = p[j] - p[i];
  const double len = chord.norm();
  int worst = -1;
  double worst_d = tolerance;
  for (int k = i + 1; k < j; ++k) {
    const double d = len > 0.0 ? std::abs(cross(chord, p[k] - p[i])) / len : (p[k] - p[i]).norm();
    if (d > worst_d) worst_d = d, worst = k;
  }
  if (worst < 0) return;
  split(p, i, worst, tolerance, cuts);
  cuts.push_back(worst);
  split(p, worst, j, tolerance, cuts);
}

double max_residual(Points p, int i, int j, const Moments& m) {
  const Eigen::Vector2d d = m.direction();
  double worst = 0.0;
  for (int k = i; k <= j; ++k) worst = std::max(worst, line_distance(p[k], m.mean, d));
  return worst;
}

Moments fit(Points p, int i, int j) { return moments_of(p.subspan(i, j - i + 1)); }

// Step 2 for one cluster [first, last]: the fitted pieces, before the size filter.
std::vector<LinePiece> pieces_of(Points p, int first, int last, const ScanLinesConfig& c) {
  std::vector<int> cuts{first};
  split(p, first, last, c.split_tolerance, cuts);
  cuts.push_back(last);
  // Interior cut points are vertices: they start the next piece, not end this one.
  std::vector<LinePiece> out;
  for (std::size_t m = 0; m + 1 < cuts.size(); ++m) {
    const int i = cuts[m], j = m + 2 < cuts.size() ? cuts[m + 1] - 1 : cuts[m + 1];
    if (j < i) continue;
    LinePiece& piece = out.emplace_back();
    piece.first = i;
    piece.last = j;
  }
  // Merge: adjacent pieces whose union fits within the tolerance.
  for (std::size_t m = 0; m + 1 < out.size();) {
    const Moments both = fit(p, out[m].first, out[m + 1].last);
    if (out[m + 1].last - out[m].first >= 2 &&
        max_residual(p, out[m].first, out[m + 1].last, both) <= c.split_tolerance) {
      out[m].last = out[m + 1].last;
      out.erase(out.begin() + static_cast<long>(m) + 1);
    } else {
      ++m;
    }
  }
  // Refit, trim end points off the fit, set the end feet.
  for (LinePiece& piece : out) {
    piece.moments = fit(p, piece.first, piece.last);
    for (int round = 0; round < 2 && piece.last - piece.first >= 2; ++round) {
      const Eigen::Vector2d d = piece.moments.direction();
      bool trimmed = false;
      if (line_distance(p[piece.first], piece.moments.mean, d) > c.split_tolerance) ++piece.first, trimmed = true;
      if (line_distance(p[piece.last], piece.moments.mean, d) > c.split_tolerance) --piece.last, trimmed = true;
      if (!trimmed) break;
      piece.moments = fit(p, piece.first, piece.last);
    }
    const Eigen::Vector2d d = piece.moments.direction();
    piece.a = project_on_line(p[piece.first], piece.moments.mean, d);
    piece.b = project_on_line(p[piece.last], piece.moments.mean, d);
  }
  return out;
}

// Step 3: the vertex between consecutive pieces, if they turn enough and meet near their ends.
std::optional<ScanVertex> vertex_between(const LinePiece& u, const LinePiece& v, const ScanLinesConfig& c) {
  const Eigen::Vector2d du = (u.b - u.a).normalized(), dv = (v.b - v.a).normalized();
  const double turn = std::atan2(cross(du, dv), du.dot(dv));
  if (std::abs(turn) < c.min_turn) return std::nullopt;
  // u.a + s du = v.a + t dv
  const double s = cross(v.a - u.a, dv) / cross(du, dv);
  const Eigen::Vector2d x = u.a + s * du;
  if ((x - u.b).norm() > c.max_vertex_gap || (x - v.a).norm() > c.max_vertex_gap) return std::nullopt;
  return ScanVertex{x, turn > 0.0};
}

// Step 5: the cluster as a circular arc, if it is one.
std::optional<CircleFit> arc_of(const ScanPoints& s, int first, int last, const ScanLinesConfig& c) {
  Points p(s.points);
  if (last - first + 1 < c.min_circle_points) return std::nullopt;
  if ((p[last] - p[first]).norm() > 2.0 * c.max_radius) return std::nullopt;
  const std::optional<CircleFit> circle = fit_circle(p.subspan(first, last - first + 1));
  if (!circle || circle->radius < c.min_radius || circle->radius > c.max_radius) return std::nullopt;
  if (circle->rms > c.circle_tolerance) return std::nullopt;
  const Moments line = fit(p, first, last);
  const Eigen::Vector2d o = s.origin((first + last) / 2);
  if ((circle->centre - o).norm() <= (line.mean - o).norm()) return std::nullopt;  // concave arc
  if (std::sqrt(line.mse()) <= 2.0 * circle->rms || max_residual(p, first, last, line) <= c.split_tolerance)
    return std::nullopt;
  return circle;
}

// Step 4: is the end `i` of a cluster, next to point `j` (the neighbouring cluster's end; -1 at
// the ends of the scan), free?
bool free_end(const ScanPoints& s, int i, int j, bool gap, const ScanLinesConfig& c) {
  if (gap) return true;
  return j >= 0 && (s.points[j] - s.origin(j)).norm() > (s.points[i] - s.origin(i)).norm() + c.break_distance;
}

// Step 4: where the surface of `piece` ends beyond its end point `i` (`inner`: the piece's
// next point inward): the piece's line met by the ray half a beam step beyond point i.
Eigen::Vector2d end_beyond(const ScanPoints& s, const LinePiece& piece, int i, int inner, const ScanLinesConfig& c) {
  const Eigen::Vector2d foot = i == piece.first ? piece.a : piece.b;
  if (inner == i) return foot;
  const Eigen::Vector2d o = s.origin(i), u = s.points[i] - o, v = s.points[inner] - o;
  const double half = 0.5 * std::atan2(cross(v, u), v.dot(u));  // from the inner beam on, half a step more
  const Eigen::Vector2d w(std::cos(half) * u.x() - std::sin(half) * u.y(),
                          std::sin(half) * u.x() + std::cos(half) * u.y());
  const Eigen::Vector2d d = piece.b - piece.a;
  const double denom = cross(w, d);
  if (std::abs(denom) < 1e-12) return foot;
  const double t = cross(foot - o, d) / denom;
  const Eigen::Vector2d x = o + t * w;
  return t > 0.0 && (x - foot).norm() <= c.max_vertex_gap ? x : foot;
}

}  // namespace

void ScanLinesConfig::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw ConfigError(std::string("scan lines: ") + what);
  };
  require(break_distance >= 0.0, "break_distance must be >= 0");
  require(break_angle > 0.0 && break_angle < std::numbers::pi / 2, "break_angle must be in (0, 90) degrees");
  require(split_tolerance > 0.0, "split_tolerance must be > 0");
  require(min_points >= 2, "min_points must be >= 2");
  require(min_length >= 0.0, "min_length must be >= 0");
  require(min_turn > 0.0 && min_turn < std::numbers::pi, "min_turn must be in (0, 180) degrees");
  require(max_vertex_gap >= 0.0, "max_vertex_gap must be >= 0");
  require(min_circle_points >= 3, "min_circle_points must be >= 3");
  require(min_radius > 0.0 && max_radius >= min_radius, "0 < min_radius <= max_radius required");
  require(circle_tolerance > 0.0, "circle_tolerance must be > 0");
}

std::vector<ScanCluster> segment_scan(const ScanPoints& scan, const ScanLinesConfig& config) {
  config.validate();
  if (scan.origins.size() != 1 && scan.origins.size() != scan.points.size())
    throw ConfigError("scan lines: origins must hold one entry or one per point");
  if (scan.after_gap.size() > scan.points.size() + 1)
    throw ConfigError("scan lines: after_gap must hold at most one entry per point and one more");
  const int n = static_cast<int>(scan.points.size());
  std::vector<ScanCluster> clusters;
  for (int first = 0; first < n;) {
    int last = first;
    while (last + 1 < n && !breaks(scan, last, config)) ++last;
    ScanCluster cluster;
    cluster.first = first;
    cluster.last = last;
    cluster.circle = arc_of(scan, first, last, config);
    if (!cluster.circle) {
      for (LinePiece& piece : pieces_of(scan.points, first, last, config))
        if (piece.last - piece.first + 1 >= config.min_points && (piece.b - piece.a).norm() >= config.min_length)
          cluster.pieces.push_back(piece);
      for (std::size_t m = 0; m + 1 < cluster.pieces.size(); ++m)
        if (auto v = vertex_between(cluster.pieces[m], cluster.pieces[m + 1], config)) cluster.vertices.push_back(*v);
    }
    if (!cluster.pieces.empty()) {
      const LinePiece &front = cluster.pieces.front(), &back = cluster.pieces.back();
      if (front.first == first && free_end(scan, first, first - 1, scan.gap_before(first), config))
        cluster.free_first = end_beyond(scan, front, first, std::min(first + 1, front.last), config);
      if (back.last == last && free_end(scan, last, last + 1 < n ? last + 1 : -1, scan.gap_before(last + 1), config))
        cluster.free_last = end_beyond(scan, back, last, std::max(last - 1, back.first), config);
    }
    clusters.push_back(std::move(cluster));
    first = last + 1;
  }
  return clusters;
}

}  // namespace echoloc
