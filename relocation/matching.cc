#include "relocation/matching.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/distances.h"

namespace echoloc {

double Matcher::offset_of(const PlacedPose& robot, const std::vector<const Echo*>& echoes, const Match& m) const {
  const Echo& e = *echoes[m.observation];
  const Eigen::Vector2d s = robot.sensor(e);
  return robot.offset(e, reflection(s, scene_.targets()[m.target]).point - s);
}

bool Matcher::candidate(const PlacedPose& robot, const Echo& e, int target, const HeadingInterval& h,
                        Candidate& c) const {
  const Eigen::Vector2d s = robot.sensor(e);
  const Target& t = scene_.targets()[target];
  const Prediction p = reflection(s, t);
  if (!p.visible()) return false;
  const double error = std::abs(p.range - e.range);
  if (error > e.gate) return false;  // Eq. 3.3 (widened by odometry where a trajectory asks)
  const double offset = robot.offset(e, p.point - s), half = config_.sensor.half_cone(t.type);
  if (offset - half > h.hi || offset + half < h.lo) return false;  // Eq. 3.2 for no heading in h
  c = {error, p.range, target, offset, half, p.point};
  return true;
}

bool Matcher::visible(const PlacedPose& robot, const Echo& e, const Candidate& c) const {
  return !scene_.occluded(robot.sensor(e), c.point, c.target);
}

void Matcher::accept(const Echo& e, const Candidate& c, HeadingInterval& h, std::vector<Match>& matches) const {
  h.lo = std::max(h.lo, c.offset - c.half);
  h.hi = std::min(h.hi, c.offset + c.half);
  matches.push_back({e.observation, c.target, e.range - c.predicted});
}

Matcher::Sweep Matcher::sweep(const HeadingInterval& h) const {
  if (!h.bounded()) return {{1.0, 0.0}, {1.0, 0.0}, 2.0 * std::numbers::pi};
  const double half = widest_half_, lo = h.lo - half;
  const double span = std::max(0.0, h.hi + half - lo);  // empty h: no width, and none passes
  return {{std::cos(lo), std::sin(lo)}, {std::cos(lo + span), std::sin(lo + span)}, span};
}

void Matcher::candidates(const PlacedPose& robot, const Echo& e, const HeadingInterval& h, const Sweep& bearings,
                         const std::vector<Match>& matches, std::vector<Candidate>& out) const {
  out.clear();
  const double re = e.gate;
  // Reflection points whose bearing some heading in h puts within the widest half cone of the
  // axis (Eq. 3.2), at ranges within the gate r_e of R (Eq. 3.3).
  const Eigen::Vector2d axis = robot.axis(e);
  const auto turn = [&](const Eigen::Vector2d& v) {
    return Eigen::Vector2d(axis.x() * v.x() - axis.y() * v.y(), axis.x() * v.y() + axis.y() * v.x());
  };
  const double r0 = std::max(0.0, e.range - re), r1 = e.range + re;
  const Eigen::Vector2d s = robot.sensor(e);
  thread_local std::vector<int> near;
  near.clear();
  scene_.query(sector_box(s, r0, r1, turn(bearings.lo), turn(bearings.hi), bearings.span), s, r0, r1, near);
  Candidate c;
  for (int t : near) {
    if (config_.unique_features &&
        std::any_of(matches.begin(), matches.end(), [t](const Match& m) { return m.target == t; }))
      continue;
    if (candidate(robot, e, t, h, c)) out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.error < b.error || (a.error == b.error && a.target < b.target);
  });
}

bool Matcher::feasible(const PlacedPose& robot, const Echo& e1, int t1, const Echo& e2, int t2, HeadingInterval& h,
                       std::vector<Match>& matches) const {
  // The robot stands on the map's free ground (grown by kGroundMargin); a map without free
  // space holds every position.
  if (!scene_.ground().holds(robot.P)) return false;
  Candidate c1, c2;
  if (!candidate(robot, e1, t1, h, c1)) return false;
  HeadingInterval h1 = h;
  accept(e1, c1, h1, matches);
  if (!candidate(robot, e2, t2, h1, c2) || !visible(robot, e1, c1) || !visible(robot, e2, c2)) {
    matches.clear();
    return false;
  }
  accept(e2, c2, h1, matches);
  h = h1;
  return true;
}

bool Matcher::match_remaining(const Pose2& pose, std::span<const Echo> echoes, HeadingInterval& h,
                              std::vector<Match>& matches, int needed) const {
  const PlacedPose robot(pose);
  thread_local std::vector<Candidate> found;
  thread_local std::vector<char> matched;  // by observation: the echoes `matches` already holds
  matched.clear();
  for (const Match& m : matches) {
    if (m.observation >= static_cast<int>(matched.size())) matched.resize(m.observation + 1, 0);
    matched[m.observation] = 1;
  }
  int left = static_cast<int>(echoes.size() - matches.size());  // echoes still to try
  Sweep cones = sweep(h);                                       // changes only when a match narrows h
  for (const Echo& e : echoes) {
    if (e.observation < static_cast<int>(matched.size()) && matched[e.observation]) continue;
    --left;
    candidates(robot, e, h, cones, matches, found);
    for (const Candidate& c : found)
      if (visible(robot, e, c)) {
        accept(e, c, h, matches);
        cones = sweep(h);
        break;
      }
    if (static_cast<int>(matches.size()) + left < needed) return false;
  }
  return static_cast<int>(matches.size()) >= needed;
}

double Matcher::trial_heading_offset(const Pose2& pose, std::span<const Echo> echoes, const std::vector<Match>& matches,
                                     const HeadingInterval& h) const {
  const PlacedPose robot(pose);
  const std::vector<const Echo*> by_observation = echoes_by_observation(echoes);
  std::vector<double> offsets;
  for (const Match& m : matches) offsets.push_back(offset_of(robot, by_observation, m));
  const double mean = offsets.empty() ? 0.0 : circular_mean(offsets);
  return h.empty() ? mean : std::clamp(mean, h.lo, h.hi);
}

HeadingInterval Matcher::heading_interval(const Pose2& pose, std::span<const Echo> echoes,
                                          const std::vector<Match>& matches) const {
  const PlacedPose robot(pose);
  const std::vector<const Echo*> by_observation = echoes_by_observation(echoes);
  HeadingInterval h;
  for (const Match& m : matches) {
    const double offset = offset_of(robot, by_observation, m);
    const double half = config_.sensor.half_cone(scene_.targets()[m.target].type);
    h.lo = std::max(h.lo, offset - half);
    h.hi = std::min(h.hi, offset + half);
  }
  return h;
}

}  // namespace echoloc
