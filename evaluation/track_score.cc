#include "evaluation/track_score.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/errors.h"

namespace echoloc {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Metres along the true path from the track's first frame to frame `to`.
double path_to(const TrackResult& r, const SonarLog& log, int to) {
  double d = 0;
  for (int k = r.frames.front().frame + 1; k <= to; ++k)
    d += (log.frames[k].truth->translation() - log.frames[k - 1].truth->translation()).norm();
  return d;
}

}  // namespace

TrackScore score_track(const TrackResult& result, const SonarLog& log, double cpu_ms, const TrackScoreConfig& c) {
  TrackScore s;
  s.cpu_ms = cpu_ms;
  s.searches = result.stats.searches;
  s.frames = static_cast<int>(result.frames.size());
  if (result.frames.empty()) return s;
  std::vector<double> pos, head;
  int tight = 0, loose = 0, after_first = 0;
  for (const TrackFrame& f : result.frames) {
    if (!log.frames[f.frame].truth) throw InputError("frame " + std::to_string(f.frame) + " has no truth");
    if (f.status == TrackStatus::Ambiguous) ++s.ambiguous;
    if (f.status == TrackStatus::Lost) ++s.lost;
    if (s.first_lock >= 0) ++after_first;
    if (f.status != TrackStatus::Locked) continue;
    if (s.first_lock < 0) {
      s.first_lock = f.frame;
      after_first = 1;
    }
    ++s.locked;
    const Pose2& t = *log.frames[f.frame].truth;
    const double dp = std::hypot(f.pose->x - t.x, f.pose->y - t.y), dh = std::abs(wrap_angle(f.pose->theta - t.theta));
    pos.push_back(dp);
    head.push_back(dh);
    tight += dp <= c.tight_xy && dh <= c.tight_theta;
    loose += dp <= c.loose_xy && dh <= c.loose_theta;
    s.false_locks += dp > c.false_xy || dh > c.false_theta;
  }
  s.online_first_lock = result.stats.online_first_lock;
  if (s.locked > 0) {
    s.coverage = static_cast<double>(s.locked) / after_first;
    s.within_tight = static_cast<double>(tight) / s.locked;
    s.within_loose = static_cast<double>(loose) / s.locked;
    s.metres_before_lock = path_to(result, log, s.first_lock);
  }
  if (s.online_first_lock >= 0) s.metres_before_online_lock = path_to(result, log, s.online_first_lock);
  s.median_position_error = median(pos);
  s.median_heading_error = median(head);
  return s;
}

std::string track_table(const std::string& title, const TrackScore& s) {
  char buf[1600];
  const auto pct = [](double v) { return 100.0 * v; };
  std::snprintf(buf, sizeof buf,
                "%s\n"
                "  frames                   %d (locked %d, ambiguous %d, lost %d)\n"
                "  coverage                 %.1f %% of the frames locked from the first lock on\n"
                "  locked within 0.10 m/5d  %.1f %%\n"
                "  locked within 0.25 m/10d %.1f %%\n"
                "  false locks (>1 m/10d)   %d\n"
                "  first lock               frame %d, after %.1f m (online: frame %d, after %.1f m)\n"
                "  median error (locked)    %.3f m / %.2f deg\n"
                "  CPU, whole drive         %.2f s (%d searches)\n",
                title.c_str(), s.frames, s.locked, s.ambiguous, s.lost, pct(s.coverage), pct(s.within_tight),
                pct(s.within_loose), s.false_locks, s.first_lock, s.metres_before_lock, s.online_first_lock,
                s.metres_before_online_lock, s.median_position_error, s.median_heading_error * 180.0 / M_PI,
                s.cpu_ms / 1000.0, s.searches);
  return buf;
}

nlohmann::json track_json(const TrackScore& s) {
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"frames", s.frames},
          {"locked", s.locked},
          {"ambiguous", s.ambiguous},
          {"lost", s.lost},
          {"coverage", s.coverage},
          {"within_0.10m_5deg", s.within_tight},
          {"within_0.25m_10deg", s.within_loose},
          {"false_locks", s.false_locks},
          {"first_lock", s.first_lock},
          {"metres_before_lock", s.metres_before_lock},
          {"online_first_lock", s.online_first_lock},
          {"metres_before_online_lock", s.metres_before_online_lock},
          {"median_position_error", num(s.median_position_error)},
          {"median_heading_error", num(s.median_heading_error)},
          {"cpu_ms", s.cpu_ms},
          {"searches", s.searches}};
}

}  // namespace echoloc
