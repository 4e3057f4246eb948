#pragma once
// Step 1 of Algorithm 1: pairings of two returns with two targets, the binary constraints that
// prune them before any pose is computed, and generate_locations (0, 1 or 2 trial poses each).
//
// With the robot at position P and heading theta, sensor i sits at p_i = P + R(theta) s_i.
// Matched to a plane face (n . x = c, n towards the free side) its range R_i puts P on the line
//   n . P = c + R_i - n . R(theta) s_i                      (Fig. 3-5)
// and matched to a point or cylinder (centre q, radius r, r = 0 for points) on the circle
//   |P + R(theta) s_i - q| = R_i + r                       (Figs. 3-6, 3-7)
// The trial heading assumes each sensor looks straight at its target (the centre of its cone,
// Eq. 3.2): theta = mean_i(theta_t,i - theta_s,i), iterated with P since theta_t of a point
// depends on where the sensor is.
#include <cmath>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "data/observations.h"
#include "geometry/intersections.h"
#include "geometry/scene.h"
#include "geometry/target.h"
#include "relocation/config.h"

namespace echoloc {

// A target as a hypothesis: one reflecting face of a plane, or a point or cylinder.
struct Face {
  int target = 0;  // scene index
  TargetType type = TargetType::Plane;
  Eigen::Vector2d n{0, 0};           // plane: unit normal towards the reflecting side
  double c = 0;                      // plane: n . x = c on the wall
  double alpha = 0;                  // plane: theta_t, the bearing from a sensor to the wall (-n)
  Eigen::Vector2d p{0, 0}, q{0, 0};  // plane: segment ends; point, cylinder: p = centre
  double radius = 0;                 // cylinder radius, 0 otherwise
  bool is_plane() const { return type == TargetType::Plane; }
};

// The faces of all targets: two per two-sided plane, one per other target.
std::vector<Face> make_faces(const Scene& scene);

// Smallest distance between the two targets' shapes (segments, points, circle surfaces).
double face_distance(const Face& a, const Face& b);

// Unary constraint (a face's visibility region): an upper bound on the range at which any
// sensor can see plane face f, every perpendicular from f being blocked by a wall nearer than
// that (Scene::occluded's sense); at most `limit`, which is also the answer for corners, edges
// and cylinders. A return of range R cannot come from f if R - r_e exceeds it.
double face_clearance(const Scene& scene, const Face& f, double limit);

// An observation prepared for the search.
struct Echo {
  Eigen::Vector2d s{0, 0};  // sensor position in the robot frame
  double heading = 0;       // sensor axis in the robot frame (theta_s relative to the robot)
  Eigen::Vector2d u{1, 0};  // unit vector along that axis
  double range = 0;         // R
  int observation = 0;      // index into the observations
  // Standard deviation of the sensor's position offset from the odometry that carried it into
  // the last frame (metres; 0 for a scan's, or the last frame's, returns): RelocationConfig::odometry.
  double carried = 0.0;
  // The return's range gate (Eq. 3.3), metres; 0: r_e (RelocationConfig::range_tolerance).
  double gate = 0.0;
};

// The observations' echoes within [min_range, max_range]; with `odometry`, each carries the
// position sigma that model gives its `travelled` (Echo::carried), and with gate_sigmas > 0 its
// gate widened from r_e = range_tolerance to sqrt(r_e^2 + (gate_sigmas carried)^2). The search
// and verification of one rigid pose widen no gate (a wider gate lets wrong places gain more
// than the right one: docs/segments.md); a trajectory's first matching does (relocation/trajectory.h).
std::vector<Echo> make_echoes(std::span<const Observation> obs, double min_range, double max_range,
                              const OdometryConfig* odometry = nullptr, double range_tolerance = 0.0,
                              double gate_sigmas = 0.0);

// A return's range gate (Eq. 3.3): Echo::gate, or r_e.
inline double range_gate(const Echo& e, double range_tolerance) { return e.gate > 0.0 ? e.gate : range_tolerance; }

// The echoes by observation index (nullptr where an observation made none): matches name
// their return by observation, and a segment has hundreds of both.
std::vector<const Echo*> echoes_by_observation(std::span<const Echo> echoes);

// Two returns of one frame, prepared once for the binary constraints of all their pairings.
struct EchoPair {
  EchoPair(const Echo& e1, const Echo& e2, const RelocationConfig& config);
  const Echo& e1;
  const Echo& e2;
  double spacing;  // |s1 - s2|
  // How far apart two points (corners, edges, cylinder surfaces) can be if e1 heard one and
  // e2 the other at a pose step 2 accepts: in the robot frame each lies within r_e of its
  // range R_i from its sensor s_i, in a direction phi_i whose offsets from the sensor axes
  // differ by at most beta (Eq. 3.2 at one heading, as step 2 tests it):
  //   |p1 - p2| = |s1 + rho1 v(phi1) - s2 - rho2 v(phi2)|,  |rho_i - R_i| <= r_e.
  // An interval that contains every such distance (sampled in phi1, the nearest and farthest
  // phi2 in closed form, widened by the sampling's Lipschitz bound).
  double point_lo, point_hi;
  // How far a point heard by one lies in front of the wall heard by the other (its distance
  // from the wall's line, positive on the side the wall faces), at such a pose: with the wall
  // seen along psi and the point along phi, psi - phi is fixed within beta of a_wall - a_point,
  //   h = rho_wall + m(psi) . (s_wall - s_point) - rho_point cos(psi - phi),
  // in closed form. [0]: e1 heard the point, e2 the wall; [1]: the other way round.
  double wall_lo[2], wall_hi[2];
  double cos_beta;  // cos(beta), for generate_locations
};

// The binary constraints for the pairings e1:f1, e2:f2 (section 3.2, step 1):
//  - binary angle constraint (plane-plane): the headings each plane implies, theta_t - theta_s,
//    agree within beta;
//  - visibility regions: sensor 1 lies on the locus at range R1 in front of f1 (an offset copy
//    of a plane segment, a circle around a point), sensor 2 likewise; the loci must come within
//    |s1 - s2| (+ r_e slack) of each other, since the sensors are rigidly mounted;
//  - binary distance constraints: two points' distance lies in EchoPair::point_lo .. point_hi,
//    a point's distance in front of a wall in wall_lo .. wall_hi (both widened by cylinders'
//    radii). Exact with respect to step 2: a pairing they reject has no feasible trial pose.
bool binary_constraints(const EchoPair& pair, const Face& f1, const Face& f2, const RelocationConfig& config);
bool binary_constraints(const Echo& e1, const Face& f1, const Echo& e2, const Face& f2, const RelocationConfig& config);

struct TrialPose {
  Eigen::Vector2d position{0, 0};
  Eigen::Vector2d heading{1, 0};  // (cos theta, sin theta)
  // theta itself, for the few trial poses that pass step 2.
  double theta() const { return std::atan2(heading.y(), heading.x()); }
};

// A robot pose with its rotation evaluated once, so that sensor positions, axes and cone
// tests need no trigonometry.
struct PlacedPose {
  PlacedPose(const Pose2& pose);  // implicit: any pose can be placed
  explicit PlacedPose(const TrialPose& trial);
  Eigen::Vector2d rotate(const Eigen::Vector2d& v) const { return {c * v.x() - s * v.y(), s * v.x() + c * v.y()}; }
  Eigen::Vector2d sensor(const Echo& e) const { return P + rotate(e.s); }
  Eigen::Vector2d axis(const Echo& e) const { return rotate(e.u); }
  // Angle from sensor e's axis to direction v: theta_t - (theta + theta_s), in (-pi, pi].
  double offset(const Echo& e, const Eigen::Vector2d& v) const;

  Eigen::Vector2d P;
  double c, s;
};

// generate_locations: the 0, 1 or 2 trial poses of the pairings e1:f1, e2:f2. Near-tangent
// constraints that miss by up to r_e still give their closest-approach point.
int generate_locations(const Echo& e1, const Face& f1, const Echo& e2, const Face& f2, const RelocationConfig& config,
                       TrialPose out[2]);
// The same for the pair's two returns, with what the pair prepared once.
int generate_locations(const EchoPair& pair, const Face& f1, const Face& f2, const RelocationConfig& config,
                       TrialPose out[2]);

}  // namespace echoloc
