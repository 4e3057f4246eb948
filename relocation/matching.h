#pragma once
// Steps 2 and 3 of Algorithm 1: feasibility of a trial pose for its generating pairings, and
// prediction and matching of the other returns.
//
// The heading is carried as an interval, not a point: sensor k matched to a target at bearing
// theta_t constrains the robot heading to theta_t - theta_s,k +- beta/2 (Eq. 3.2), beta the
// cone of the target's type (config.sensor). Eq. 3.3's gate r_e is each return's Echo::gate. Every match
// narrows the interval; a candidate whose cone misses it is rejected. The trial heading handed
// to refinement is the mean bearing offset of the matches (the thesis's rule), kept inside it.
#include <span>
#include <vector>

#include "geometry/scene.h"
#include "relocation/config.h"
#include "relocation/hypothesis.h"
#include "relocation/solution.h"

namespace echoloc {

// Robot headings theta + [lo, hi] consistent with all cones so far (offsets from theta).
struct HeadingInterval {
  double lo = -1e9, hi = 1e9;
  bool empty() const { return lo > hi; }
  bool bounded() const { return lo > -1e8 && hi < 1e8; }
};

class Matcher {
 public:
  Matcher(const Scene& scene, const RelocationConfig& config)
      : scene_(scene), config_(config), widest_half_(0.5 * config.sensor.widest_cone()) {}

  // Step 2: is the trial pose feasible for its generating pairings e1:t1 and e2:t2? The robot
  // must stand on the scene's ground (geometry/ground.h: the map's free space, if it has one).
  // Each target must be on its reflecting side (free side, segment, wedge), at range R within r_e,
  // in the cone (Eq. 3.2) for a common heading (h becomes the interval of such headings), and
  // not occluded. On success `matches` holds the two pairings.
  bool feasible(const PlacedPose& robot, const Echo& e1, int t1, const Echo& e2, int t2, HeadingInterval& h,
                std::vector<Match>& matches) const;

  // Step 3: predicted returns of the targets visible from `robot` matched to the echoes not yet
  // in `matches` (Eq. 3.3; the closest prediction wins, each echo used once). Stops early, and
  // returns false, as soon as `needed` matches can no longer be reached.
  bool match_remaining(const Pose2& robot, std::span<const Echo> echoes, HeadingInterval& h,
                       std::vector<Match>& matches, int needed) const;

  // Trial heading (step 2): the mean over `matches` of the offset at which each sensor would
  // look straight at its target, clamped into h; as an offset from robot.theta.
  double trial_heading_offset(const Pose2& robot, std::span<const Echo> echoes, const std::vector<Match>& matches,
                              const HeadingInterval& h) const;

  // The heading interval implied by `matches` at `robot` (empty if they disagree).
  HeadingInterval heading_interval(const Pose2& robot, std::span<const Echo> echoes,
                                   const std::vector<Match>& matches) const;

 private:
  struct Candidate {
    double error;      // |R_hat - R|
    double predicted;  // R_hat
    int target;
    double offset;  // robot heading offset at which the sensor looks straight at the target
    double half;    // half the cone of the target's type
    Eigen::Vector2d point;
  };
  // The candidate e:target if it passes Eq. 3.3 and Eq. 3.2 for some heading in h (no occlusion).
  bool candidate(const PlacedPose& robot, const Echo& e, int target, const HeadingInterval& h, Candidate& c) const;
  // The bearings of reflection points, relative to a sensor's axis, that some heading in h puts
  // within the widest half cone of the axis (Eq. 3.2): from `lo`, `span` radians counter-clockwise (a whole
  // turn for an unbounded h), as unit vectors, so that each return's sector is turned to its
  // axis without trigonometry.
  struct Sweep {
    Eigen::Vector2d lo{1.0, 0.0}, hi{1.0, 0.0};
    double span = 0.0;
  };
  Sweep sweep(const HeadingInterval& h) const;
  // All geometric candidates for echo e, closest first (`bearings` is sweep(h)).
  void candidates(const PlacedPose& robot, const Echo& e, const HeadingInterval& h, const Sweep& bearings,
                  const std::vector<Match>& matches, std::vector<Candidate>& out) const;
  bool visible(const PlacedPose& robot, const Echo& e, const Candidate& c) const;
  void accept(const Echo& e, const Candidate& c, HeadingInterval& h, std::vector<Match>& matches) const;
  // The robot heading offset at which the matched sensor looks straight at its target (the
  // echoes by observation: echoes_by_observation).
  double offset_of(const PlacedPose& robot, const std::vector<const Echo*>& echoes, const Match& m) const;

  const Scene& scene_;
  const RelocationConfig& config_;
  double widest_half_;  // half the widest cone over the target types
};

}  // namespace echoloc
