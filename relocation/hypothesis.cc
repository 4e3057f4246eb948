#include "relocation/hypothesis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "geometry/distances.h"

namespace echoloc {
namespace {

// Largest distance from x to the segment ab (attained at an end).
double far_distance(const Eigen::Vector2d& x, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::max((x - a).norm(), (x - b).norm());
}

// The sensor's locus for echo e on face f: plane -> offset segment; point -> circle.
struct Locus {
  bool segment;
  Eigen::Vector2d a, b;  // segment ends, or circle centre in a
  double radius;
};

Locus locus(const Echo& e, const Face& f) {
  if (f.is_plane()) return {true, f.p + e.range * f.n, f.q + e.range * f.n, 0.0};
  return {false, f.p, f.p, e.range + f.radius};
}

// Smallest distance between two loci.
double locus_distance(const Locus& u, const Locus& v) {
  if (u.segment && v.segment) return segment_distance(u.a, u.b, v.a, v.b);
  if (!u.segment && !v.segment) {
    const double d = (u.a - v.a).norm();
    if (d > u.radius + v.radius) return d - u.radius - v.radius;
    return std::max(0.0, std::abs(u.radius - v.radius) - d);
  }
  const Locus& seg = u.segment ? u : v;
  const Locus& circ = u.segment ? v : u;
  const double near = point_segment_distance(circ.a, seg.a, seg.b);
  const double far = far_distance(circ.a, seg.a, seg.b);
  if (circ.radius < near) return near - circ.radius;
  if (circ.radius > far) return circ.radius - far;
  return 0.0;
}

struct Constraint {
  bool line;
  Line l;
  Circle c;
};

// Figs. 3-5 to 3-7: the robot-position constraint of echo e matched to face f at heading theta.
Constraint position_constraint(const Echo& e, const Face& f, double c, double s) {
  const Eigen::Vector2d offset(c * e.s.x() - s * e.s.y(), s * e.s.x() + c * e.s.y());
  if (f.is_plane()) return {true, {f.n, f.c + e.range - f.n.dot(offset)}, {}};
  return {false, {}, {f.p - offset, e.range + f.radius}};
}

Intersections intersect(const Constraint& a, const Constraint& b, double slack) {
  if (a.line && b.line) return intersect(a.l, b.l);
  if (a.line) return intersect(a.l, b.c, slack);
  if (b.line) return intersect(b.l, a.c, slack);
  return intersect(a.c, b.c, slack);
}

}  // namespace

std::vector<Face> make_faces(const Scene& scene) {
  std::vector<Face> faces;
  const auto& targets = scene.targets();
  for (int k = 0; k < static_cast<int>(targets.size()); ++k) {
    const Target& t = targets[k];
    Face f;
    f.target = k;
    f.type = t.type;
    f.p = t.a;
    f.q = t.b;
    f.radius = t.type == TargetType::Cylinder ? t.radius : 0.0;
    if (t.type != TargetType::Plane) {
      faces.push_back(f);
      continue;
    }
    const Eigen::Vector2d dir = (t.b - t.a).normalized();
    const Eigen::Vector2d left(-dir.y(), dir.x());
    for (int side : {+1, -1}) {
      if ((side > 0 && t.free_side == FreeSide::Right) || (side < 0 && t.free_side == FreeSide::Left)) continue;
      f.n = side * left;
      f.c = f.n.dot(t.a);
      f.alpha = std::atan2(-f.n.y(), -f.n.x());
      faces.push_back(f);
    }
  }
  return faces;
}

double face_distance(const Face& a, const Face& b) {
  const Locus u = a.is_plane() ? Locus{true, a.p, a.q, 0} : Locus{false, a.p, a.p, a.radius};
  const Locus v = b.is_plane() ? Locus{true, b.p, b.q, 0} : Locus{false, b.p, b.p, b.radius};
  if (!u.segment && !v.segment) return std::max(0.0, (u.a - v.a).norm() - u.radius - v.radius);
  if (u.segment && v.segment) return segment_distance(u.a, u.b, v.a, v.b);
  const Locus& seg = u.segment ? u : v;
  const Locus& circ = u.segment ? v : u;
  return std::max(0.0, point_segment_distance(circ.a, seg.a, seg.b) - circ.radius);
}

std::vector<Echo> make_echoes(std::span<const Observation> obs, double min_range, double max_range,
                              const OdometryConfig* odometry, double range_tolerance, double gate_sigmas) {
  std::vector<Echo> echoes;
  for (int k = 0; k < static_cast<int>(obs.size()); ++k) {
    const Observation& o = obs[k];
    if (!(o.range >= min_range && o.range <= max_range)) continue;
    const double carried =
        odometry != nullptr && o.travelled > 0.0 ? carried_sigma(*odometry, o.travelled).position : 0.0;
    const double gate = carried > 0.0 && gate_sigmas > 0.0 ? std::hypot(range_tolerance, gate_sigmas * carried) : 0.0;
    echoes.push_back({o.sensor.translation(),
                      o.sensor.theta,
                      {std::cos(o.sensor.theta), std::sin(o.sensor.theta)},
                      o.range,
                      k,
                      carried,
                      gate});
  }
  return echoes;
}

namespace {

// The nearest and farthest points, from w, of the arc of radius r about the origin whose
// directions lie within `half` of the unit vector u: the arc's ends, and the whole circle's
// nearest and farthest points where they lie on the arc. lo and hi are lowered and raised.
void arc_distances(const Eigen::Vector2d& w, double r, const Eigen::Vector2d& u, double half, double& lo, double& hi) {
  const double c = std::cos(half), s = std::sin(half);
  for (const Eigen::Vector2d& end : {Eigen::Vector2d(c * u.x() - s * u.y(), s * u.x() + c * u.y()),
                                     Eigen::Vector2d(c * u.x() + s * u.y(), -s * u.x() + c * u.y())}) {
    const double d = (w - r * end).norm();
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double n = w.norm();
  if (w.dot(u) >= n * c) lo = std::min(lo, std::abs(n - r));
  if (-w.dot(u) >= n * c) hi = std::max(hi, n + r);
}

// The interval of h (EchoPair::wall_lo, wall_hi) for a point heard by `point` and a wall by
// `wall`.
void in_front_of_wall(const Echo& point, const Echo& wall, const RelocationConfig& config, double& lo, double& hi) {
  // cos(psi - phi) over psi - phi within beta of a_wall - a_point.
  const double delta = std::abs(wrap_angle(wall.heading - point.heading)), beta = config.beta;
  const double c0 = std::cos(delta - beta), c1 = std::cos(delta + beta);
  const double cos_hi = delta <= beta ? 1.0 : std::max(c0, c1);
  const double cos_lo = delta >= std::numbers::pi - beta ? -1.0 : std::min(c0, c1);
  const double re = config.range_tolerance, spacing = (wall.s - point.s).norm();
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (double rho : {point.range - re, point.range + re})
    for (double c : {cos_lo, cos_hi}) {
      lo = std::min(lo, -rho * c);
      hi = std::max(hi, -rho * c);
    }
  lo += wall.range - re - spacing - 1e-6;
  hi += wall.range + re + spacing + 1e-6;
}

}  // namespace

EchoPair::EchoPair(const Echo& e1, const Echo& e2, const RelocationConfig& config)
    : e1(e1), e2(e2), spacing((e1.s - e2.s).norm()), cos_beta(std::cos(config.beta)) {
  // Directions phi1 all round (the heading is free); phi2 within beta of phi1 + (a2 - a1),
  // the union over the headings at which both cones hold their targets.
  constexpr int kSamples = 360;
  const double step = 2.0 * std::numbers::pi / kSamples;
  const Eigen::Vector2d c = e1.s - e2.s;
  const Eigen::Vector2d turn(e2.u.dot(e1.u), e1.u.x() * e2.u.y() - e1.u.y() * e2.u.x());  // a2 - a1
  point_lo = std::numeric_limits<double>::infinity();
  point_hi = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::Vector2d v1(std::cos(k * step), std::sin(k * step));
    const Eigen::Vector2d axis2(turn.x() * v1.x() - turn.y() * v1.y(), turn.y() * v1.x() + turn.x() * v1.y());
    arc_distances(c + e1.range * v1, e2.range, axis2, config.beta, point_lo, point_hi);
  }
  // Between samples the distance moves at most (R1 + R2) per radian of phi1 (w turns at R1,
  // the arc at R2); each range may be off by r_e; and a micrometre for rounding.
  const double slack = (e1.range + e2.range) * 0.5 * step + 2.0 * config.range_tolerance + 1e-6;
  point_lo = std::max(0.0, point_lo - slack);
  point_hi += slack;
  in_front_of_wall(e1, e2, config, wall_lo[0], wall_hi[0]);
  in_front_of_wall(e2, e1, config, wall_lo[1], wall_hi[1]);
}

std::vector<const Echo*> echoes_by_observation(std::span<const Echo> echoes) {
  int size = 0;
  for (const Echo& e : echoes) size = std::max(size, e.observation + 1);
  std::vector<const Echo*> out(static_cast<std::size_t>(size), nullptr);
  for (const Echo& e : echoes) out[e.observation] = &e;
  return out;
}

bool binary_constraints(const EchoPair& pair, const Face& f1, const Face& f2, const RelocationConfig& config) {
  const Echo &e1 = pair.e1, &e2 = pair.e2;
  // Binary angle constraint: both planes imply a robot heading, theta_t - theta_s, within
  // beta/2 each; they must agree within beta.
  if (f1.is_plane() && f2.is_plane() &&
      std::abs(wrap_angle((f1.alpha - e1.heading) - (f2.alpha - e2.heading))) > config.beta)
    return false;
  // Binary distance constraint: two points' distance within what the cones allow (a cylinder
  // is heard at its surface, up to its radius nearer than its centre).
  if (!f1.is_plane() && !f2.is_plane()) {
    const double d = (f1.p - f2.p).norm(), radii = f1.radius + f2.radius;
    if (d + radii < pair.point_lo || d - radii > pair.point_hi) return false;
  } else if (f1.is_plane() != f2.is_plane()) {  // a point's distance in front of a wall
    const int k = f2.is_plane() ? 0 : 1;
    const Face& point = k == 0 ? f1 : f2;
    const Face& wall = k == 0 ? f2 : f1;
    const double h = wall.n.dot(point.p) - wall.c;
    if (h + point.radius < pair.wall_lo[k] || h - point.radius > pair.wall_hi[k]) return false;
  }
  // Visibility regions: the loci of the two sensors must come within the sensors' spacing.
  return locus_distance(locus(e1, f1), locus(e2, f2)) <= pair.spacing + 2.0 * config.range_tolerance;
}

bool binary_constraints(const Echo& e1, const Face& f1, const Echo& e2, const Face& f2,
                        const RelocationConfig& config) {
  return binary_constraints(EchoPair(e1, e2, config), f1, f2, config);
}

// A plane face seen along its normal n from u along it (u in [0, L] from p towards q) at range
// v: the path to the foot is blocked by any wall crossing it farther than the 1 cm next to the
// foot that occlusion tests leave out. Between consecutive breakpoints (the walls' ends, in u),
// a wall either spans the whole interval or none of it, and one spanning it everywhere at
// v >= 2 cm blocks every path longer than its farther end: the interval's bound is the least
// such end. The face's clearance is the largest bound (walls ignored only raise it: still an
// upper bound). Cylinders are ignored as walls.
double face_clearance(const Scene& scene, const Face& f, double limit) {
  if (!f.is_plane()) return limit;
  const Eigen::Vector2d along = f.q - f.p;
  const double length = along.norm();
  const Eigen::Vector2d d = along / length;
  Eigen::AlignedBox2d box(f.p);
  for (const Eigen::Vector2d& x : {f.q, Eigen::Vector2d(f.p + limit * f.n), Eigen::Vector2d(f.q + limit * f.n)})
    box.extend(x);
  std::vector<int> near;
  scene.query(box, near);
  struct Wall {
    double u0, v0, u1, v1;  // ends in (along, normal) coordinates, u0 <= u1
  };
  std::vector<Wall> walls;
  std::vector<double> breaks{0.0, length};
  for (int t : near) {
    const Target& w = scene.targets()[t];
    if (t == f.target || w.type != TargetType::Plane || !w.occludes()) continue;
    Wall x{(w.a - f.p).dot(d), (w.a - f.p).dot(f.n), (w.b - f.p).dot(d), (w.b - f.p).dot(f.n)};
    if (x.u0 > x.u1) std::swap(x.u0, x.u1), std::swap(x.v0, x.v1);
    if (x.u1 <= 0.0 || x.u0 >= length || x.u1 - x.u0 < 1e-9) continue;  // beside the face, or along its normal
    walls.push_back(x);
    for (double u : {x.u0, x.u1})
      if (u > 0.0 && u < length) breaks.push_back(u);
  }
  std::sort(breaks.begin(), breaks.end());
  double most = 0.0;
  for (std::size_t k = 0; k + 1 < breaks.size() && most < limit; ++k) {
    const double a = breaks[k], b = breaks[k + 1];
    if (b <= a) continue;  // a repeated break: its point belongs to the neighbouring intervals
    double bound = limit;
    for (const Wall& x : walls) {
      if (x.u0 > a || x.u1 < b) continue;  // does not span [a, b] (exact: the breaks are its ends)
      const auto v = [&](double u) { return x.v0 + (x.v1 - x.v0) * (u - x.u0) / (x.u1 - x.u0); };
      const double va = v(a), vb = v(b);
      if (std::min(va, vb) >= 0.02) bound = std::min(bound, std::max(va, vb));
    }
    most = std::max(most, bound);
  }
  return most;
}

namespace {

// Headings as unit vectors (cos, sin) so the trial heading needs no trigonometry: products
// add angles, conj subtracts them, and a normalised sum is the circular mean.
using Heading = Eigen::Vector2d;
Heading times(const Heading& a, const Heading& b) {
  return {a.x() * b.x() - a.y() * b.y(), a.x() * b.y() + a.y() * b.x()};
}
Heading conj(const Heading& a) { return {a.x(), -a.y()}; }

// The robot heading at which sensor e looks straight at face f from robot position P, the
// sensor's offset turned by the current heading estimate H.
// For a plane this is fixed by its normal: theta = alpha - theta_s.
Heading plane_heading(const Echo& e, const Face& f) { return times(Heading(-f.n), conj(e.u)); }

Heading heading_towards(const Echo& e, const Face& f, const Eigen::Vector2d& P, const Heading& H) {
  if (f.is_plane()) return plane_heading(e, f);
  const Eigen::Vector2d d = f.p - (P + times(H, e.s));
  return times(d.normalized(), conj(e.u));
}

Intersections positions_at(const Echo& e1, const Face& f1, const Echo& e2, const Face& f2, const Heading& H,
                           double slack) {
  return intersect(position_constraint(e1, f1, H.x(), H.y()), position_constraint(e2, f2, H.x(), H.y()), slack);
}

// generate_locations with cos(beta) given: the headings of the two returns must agree that well.
int locations(const Echo& e1, const Face& f1, const Echo& e2, const Face& f2, const RelocationConfig& config,
              double agree, TrialPose out[2]) {
  const double slack = config.range_tolerance;
  int n = 0;
  auto emit = [&](const Eigen::Vector2d& P, const Heading& H) { out[n++] = {P, H}; };
  if (f1.is_plane() && f2.is_plane()) {
    // The heading follows from the two normals (the binary angle constraint held); the two
    // lines meet in one point.
    const Heading H = (plane_heading(e1, f1) + plane_heading(e2, f2)).normalized();
    const Intersections x = positions_at(e1, f1, e2, f2, H, slack);
    for (int k = 0; k < x.count; ++k) emit(x.p[k], H);
    return n;
  }
  // Initial positions and headings. With a plane the heading follows from its normal. Without,
  // assume each sensor looks straight at its target: the target is then at the robot-frame
  // point z = s + (R + r) u, so P is on the circle |P - q| = |z| whatever the heading.
  Intersections start;
  Heading start_heading[2];
  if (f1.is_plane() || f2.is_plane()) {
    const Heading H = f1.is_plane() ? plane_heading(e1, f1) : plane_heading(e2, f2);
    start = positions_at(e1, f1, e2, f2, H, slack);
    start_heading[0] = start_heading[1] = H;
  } else {
    const Eigen::Vector2d z1 = e1.s + (e1.range + f1.radius) * e1.u, z2 = e2.s + (e2.range + f2.radius) * e2.u;
    start = intersect(Circle{f1.p, z1.norm()}, Circle{f2.p, z2.norm()}, slack);
    for (int k = 0; k < start.count; ++k) {
      const Heading a = times((f1.p - start.p[k]).normalized(), conj(z1.normalized()));
      const Heading b = times((f2.p - start.p[k]).normalized(), conj(z2.normalized()));
      start_heading[k] = (a + b).normalized();
    }
  }
  // Trial heading: the mean of the headings at which each sensor looks straight at its target;
  // they must agree within beta (Eq. 3.2 for both at one heading). Then P again at that heading.
  for (int k = 0; k < start.count; ++k) {
    const Eigen::Vector2d P = start.p[k];
    const Heading h1 = heading_towards(e1, f1, P, start_heading[k]), h2 = heading_towards(e2, f2, P, start_heading[k]);
    if (h1.dot(h2) < agree) continue;
    const Heading H = (h1 + h2).normalized();
    const Intersections x = positions_at(e1, f1, e2, f2, H, slack);
    if (x.count == 0) continue;
    emit((x.count == 2 && (x.p[1] - P).squaredNorm() < (x.p[0] - P).squaredNorm()) ? x.p[1] : x.p[0], H);
  }
  return n;
}

}  // namespace

int generate_locations(const Echo& e1, const Face& f1, const Echo& e2, const Face& f2, const RelocationConfig& config,
                       TrialPose out[2]) {
  return locations(e1, f1, e2, f2, config, std::cos(config.beta), out);
}

int generate_locations(const EchoPair& pair, const Face& f1, const Face& f2, const RelocationConfig& config,
                       TrialPose out[2]) {
  return locations(pair.e1, f1, pair.e2, f2, config, pair.cos_beta, out);
}

PlacedPose::PlacedPose(const Pose2& p) : P(p.x, p.y), c(std::cos(p.theta)), s(std::sin(p.theta)) {}

PlacedPose::PlacedPose(const TrialPose& t) : P(t.position), c(t.heading.x()), s(t.heading.y()) {}

double PlacedPose::offset(const Echo& e, const Eigen::Vector2d& v) const {
  const Eigen::Vector2d a = axis(e);
  return std::atan2(a.x() * v.y() - a.y() * v.x(), a.dot(v));
}

}  // namespace echoloc
