#include "relocation/matching.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace echoloc {
namespace {

// Bounding box of the annular sector {r in [r0, r1], bearing in [a0, a1]} around c.
Eigen::AlignedBox2d sector_box(const Eigen::Vector2d& c, double r0, double r1, double a0, double a1) {
  Eigen::AlignedBox2d box;
  if (a1 - a0 >= 2.0 * std::numbers::pi) {
    box.extend(c - Eigen::Vector2d::Constant(r1));
    box.extend(c + Eigen::Vector2d::Constant(r1));
    return box;
  }
  auto at = [&](double r, double a) { return Eigen::Vector2d(c + r * Eigen::Vector2d(std::cos(a), std::sin(a))); };
  for (double r : {r0, r1}) {
    box.extend(at(r, a0));
    box.extend(at(r, a1));
  }
  // The outer arc's extreme points: bearings that are multiples of 90 degrees inside [a0, a1].
  const double quarter = 0.5 * std::numbers::pi;
  for (double a = std::ceil(a0 / quarter) * quarter; a <= a1; a += quarter) box.extend(at(r1, a));
  return box;
}

}  // namespace

double Matcher::offset_of(const Pose2& robot, std::span<const Echo> echoes, const Match& m) const {
  const auto e = std::find_if(echoes.begin(), echoes.end(), [&](const Echo& x) { return x.observation == m.observation; });
  const Prediction p = target_geometry(robot.transform(e->s), scene_.targets()[m.target]);
  return wrap_angle(p.theta_t - robot.theta - e->heading);
}

bool Matcher::accept(const Pose2& robot, const Echo& e, const Candidate& c, HeadingInterval& h,
                     std::vector<Match>& matches) const {
  if (scene_.occluded(robot.transform(e.s), c.point, c.target)) return false;
  const double half = 0.5 * config_.beta;
  h.lo = std::max(h.lo, c.offset - half);
  h.hi = std::min(h.hi, c.offset + half);
  matches.push_back({e.observation, c.target, e.range - c.predicted});
  return true;
}

void Matcher::candidates(const Pose2& robot, const Echo& e, const HeadingInterval& h,
                         const std::vector<Match>& matches, std::vector<Candidate>& out) const {
  out.clear();
  const double half = 0.5 * config_.beta, re = config_.range_tolerance;
  const Eigen::Vector2d s = robot.transform(e.s);
  const double axis = robot.theta + e.heading;
  const double spread = h.bounded() ? half + std::max(std::abs(h.lo), std::abs(h.hi)) : std::numbers::pi;
  thread_local std::vector<int> near;
  near.clear();
  scene_.query(sector_box(s, std::max(0.0, e.range - re), e.range + re, axis - spread, axis + spread), near);
  for (int t : near) {
    if (config_.unique_features &&
        std::any_of(matches.begin(), matches.end(), [t](const Match& m) { return m.target == t; }))
      continue;
    const Prediction p = target_geometry(s, scene_.targets()[t]);
    if (!p.visible()) continue;
    const double error = std::abs(p.range - e.range);
    if (error > re) continue;  // Eq. 3.3
    const double offset = wrap_angle(p.theta_t - axis);
    if (offset - half > h.hi || offset + half < h.lo) continue;  // Eq. 3.2 for no heading in h
    out.push_back({error, p.range, t, offset, p.point});
  }
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.error < b.error || (a.error == b.error && a.target < b.target);
  });
}

bool Matcher::feasible(const Pose2& robot, const Echo& e, int target, HeadingInterval& h,
                       std::vector<Match>& matches) const {
  const Eigen::Vector2d s = robot.transform(e.s);
  const Prediction p = target_geometry(s, scene_.targets()[target]);
  if (!p.visible() || std::abs(p.range - e.range) > config_.range_tolerance) return false;
  const double offset = wrap_angle(p.theta_t - robot.theta - e.heading);
  const double half = 0.5 * config_.beta;
  if (offset - half > h.hi || offset + half < h.lo) return false;
  return accept(robot, e, {std::abs(p.range - e.range), p.range, target, offset, p.point}, h, matches);
}

bool Matcher::match_remaining(const Pose2& robot, std::span<const Echo> echoes, HeadingInterval& h,
                              std::vector<Match>& matches, int needed) const {
  thread_local std::vector<Candidate> found;
  int left = static_cast<int>(echoes.size());
  for (const Echo& e : echoes) {
    --left;
    const bool used = std::any_of(matches.begin(), matches.end(),
                                  [&](const Match& m) { return m.observation == e.observation; });
    if (!used) {
      candidates(robot, e, h, matches, found);
      for (const Candidate& c : found)
        if (accept(robot, e, c, h, matches)) break;
    }
    if (static_cast<int>(matches.size()) + left < needed) return false;
  }
  return static_cast<int>(matches.size()) >= needed;
}

double Matcher::trial_heading_offset(const Pose2& robot, std::span<const Echo> echoes,
                                     const std::vector<Match>& matches, const HeadingInterval& h) const {
  std::vector<double> offsets;
  for (const Match& m : matches) offsets.push_back(offset_of(robot, echoes, m));
  const double mean = offsets.empty() ? 0.0 : circular_mean(offsets);
  return h.empty() ? mean : std::clamp(mean, h.lo, h.hi);
}

HeadingInterval Matcher::heading_interval(const Pose2& robot, std::span<const Echo> echoes,
                                          const std::vector<Match>& matches) const {
  HeadingInterval h;
  const double half = 0.5 * config_.beta;
  for (const Match& m : matches) {
    const double offset = offset_of(robot, echoes, m);
    h.lo = std::max(h.lo, offset - half);
    h.hi = std::min(h.hi, offset + half);
  }
  return h;
}

}  // namespace echoloc
