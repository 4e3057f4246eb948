#pragma once
// A set of targets with the spatial index used by every query of the method: occlusion tests
// (exact CGAL predicates over a uniform grid, so a query visits only the cells it crosses) and
// box queries for the candidate targets of a return. Built once per map and shared read-only
// by many relocations (all members are const and thread-safe).
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/ground.h"
#include "geometry/sonar_model.h"

namespace echoloc {

class Scene {
 public:
  // Point targets given without a wedge get one derived from the planes meeting at them: a
  // corner is seen from the sectors under 180 degrees between adjacent walls (inside the room),
  // an edge from the sectors over 180 degrees (the free side of a convex junction). Targets
  // must be finite with positive plane lengths and radii (maps/ validates that).
  explicit Scene(std::vector<Target> targets, Ground ground = {});

  const std::vector<Target>& targets() const;
  Eigen::AlignedBox2d bounds() const;
  // Where the robot can stand (geometry/ground.h; empty: anywhere), as the map gave it: grown
  // already by the caller's margin (maps/feature_map.h's make_scene).
  const Ground& ground() const;

  // The full measurement model: target_geometry, Eq. 3.2, range limits and occlusion.
  Prediction predict(const Pose2& sensor, int target, const SonarModel& model) const;

  // True if a wall or cylinder other than `ignore` crosses the open segment from -> to. The
  // last centimetre before `to` is not tested, so a target does not occlude its own echo and
  // the walls meeting at a corner do not hide it.
  bool occluded(const Eigen::Vector2d& from, const Eigen::Vector2d& to, int ignore) const;

  // Appends the indices of all targets that may touch `box` (a superset), sorted and unique.
  void query(const Eigen::AlignedBox2d& box, std::vector<int>& out) const;

  // As query(box), keeping only the cells that reach the ring r0 <= |x - centre| <= r1: the
  // targets that may touch the part of `box` at those distances from `centre` (a superset).
  // A return's candidates: the box of its annular sector, then the ring, which discards the
  // cells a thin ring of range tolerance leaves inside or outside it.
  void query(const Eigen::AlignedBox2d& box, const Eigen::Vector2d& centre, double r0, double r1,
             std::vector<int>& out) const;

 private:
  template <class Keep>
  void query_cells(const Eigen::AlignedBox2d& box, Keep keep, std::vector<int>& out) const;
  struct Index;
  std::shared_ptr<const Index> index_;
};

}  // namespace echoloc
