#include "pipeline/track.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <deque>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "data/observations.h"
#include "geometry/errors.h"

namespace echoloc {
namespace {

// One frame of a hypothesis's history: its belief before and after the frame's returns.
struct Step {
  int frame;
  PoseBelief prior, posterior;
};

// How a frame's returns fit a hypothesis: their log-likelihood over "all clutter", and what
// the beam model expects that to be if the hypothesis is right (relocation/tracking.h).
struct Fit {
  double fit = 0, expected = 0, variance = 0;
};

// The last few frames' fits.
class RecentFit {
 public:
  void push(const FrameUpdate& u, int frames) {
    if (u.returns == 0 && u.log_likelihood == 0.0) return;  // a frame that says nothing
    fits_.push_back({u.log_likelihood - u.log_null, u.expected_fit, u.expected_fit_var});
    while (static_cast<int>(fits_.size()) > frames) fits_.pop_front();
  }
  // The log-likelihood over "all clutter" (the CUSUM-like fit test of TrackConfig::fit_margin).
  double sum() const {
    double s = 0;
    for (const Fit& f : fits_) s += f.fit;
    return s;
  }
  // How many standard deviations the fit lies below what the right place would give.
  double shortfall() const {
    double f = 0, e = 0, v = 0;
    for (const Fit& x : fits_) f += x.fit, e += x.expected, v += x.variance;
    return v > 0.0 ? (e - f) / std::sqrt(v) : 0.0;
  }

 private:
  std::deque<Fit> fits_;
};

struct Hypothesis {
  int id = 0;
  double score = 0;   // log-likelihood of the frames it was carried through (plus its birth)
  int confirmed = 0;  // later searches that found it again
  RecentFit fit;      // its last fit_frames frames
  std::vector<Step> history;
  // The map's ground (geometry/ground.h): the last position it reached without crossing a wall
  // (on a free cell, or off the map), and whether it now stands where the map never saw.
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();
  bool off_map = false;
  const PoseBelief& belief() const { return history.back().posterior; }
};

Pose2 odometry_step(const SonarLog& log, int from, int to) {
  return log.frames[from].odom.inverse().compose(log.frames[to].odom);
}

// Frame k's ranges, NaN where a sensor heard nothing.
FrameReturns returns_of(const SonarLog& log, int k, std::vector<double>& ranges) {
  const Frame& f = log.frames[k];
  ranges.assign(f.ranges.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < f.ranges.size(); ++i)
    if (f.ranges[i]) ranges[i] = *f.ranges[i];
  return {log.sensors, ranges};
}

bool same_place(const Pose2& a, const Pose2& b, const TrackConfig& c) {
  return std::hypot(a.x - b.x, a.y - b.y) <= c.merge_xy && std::abs(wrap_angle(a.theta - b.theta)) <= c.merge_theta;
}

// A belief's covariance in the map frame: the filter's plus the map's own error, a bias that
// matching the same walls again and again does not reduce (relocation/tracking.h). Measured on
// the locked frames of the real drives, position error over the filter's sigma alone has a median
// of 1.5-2.0 (consistent: 1.15); with the map's added, 0.7-1.0.
Eigen::Matrix3d in_the_map(const PoseBelief& b, const TrackConfig& c) {
  const double m2 = c.beam.map_sigma * c.beam.map_sigma;
  return b.cov + Eigen::Vector3d(m2, m2, 0.0).asDiagonal().toDenseMatrix();
}

// Whether a belief is sure enough to be called a lock: three standard deviations inside the
// bound past which a locked frame is false (1 m, 10 deg; TrackConfig::lock_sigma).
bool sure(const PoseBelief& b, const TrackConfig& c) { return c.sure(in_the_map(b, c)); }

double cpu_ms() { return 1000.0 * static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// The Rauch-Tung-Striebel smoother over one hypothesis's history, frames up to
// `last`: x_s(j) = x_f(j) + C (x_s(j+1) - x_p(j+1)), C = P_f(j) F^T P_p(j+1)^-1,
// P_s(j) = P_f(j) + C (P_s(j+1) - P_p(j+1)) C^T, F the motion's Jacobian at x_f(j).
std::vector<std::pair<int, PoseBelief>> smoothed(const SonarLog& log, const std::vector<Step>& history, int last) {
  std::vector<std::pair<int, PoseBelief>> out;
  int end = 0;
  while (end < static_cast<int>(history.size()) && history[end].frame <= last) ++end;
  if (end == 0) return out;
  out.resize(end);
  out[end - 1] = {history[end - 1].frame, history[end - 1].posterior};
  for (int j = end - 2; j >= 0; --j) {
    const PoseBelief& f = history[j].posterior;
    const PoseBelief& p = history[j + 1].prior;
    const PoseBelief& s = out[j + 1].second;
    const Pose2 delta = odometry_step(log, history[j].frame, history[j + 1].frame);
    const double c = std::cos(f.pose.theta), sn = std::sin(f.pose.theta);
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F(0, 2) = -(sn * delta.x + c * delta.y);
    F(1, 2) = c * delta.x - sn * delta.y;
    const Eigen::Matrix3d C = f.cov * F.transpose() * p.cov.inverse();
    const Eigen::Vector3d d(s.pose.x - p.pose.x, s.pose.y - p.pose.y, wrap_angle(s.pose.theta - p.pose.theta));
    const Eigen::Vector3d dx = C * d;
    PoseBelief b;
    b.pose = {f.pose.x + dx.x(), f.pose.y + dx.y(), wrap_angle(f.pose.theta + dx.z())};
    b.cov = f.cov + C * (s.cov - p.cov) * C.transpose();
    b.cov = 0.5 * (b.cov + b.cov.transpose());
    if (!b.pose.finite() || !b.cov.allFinite()) b = f;
    out[j] = {history[j].frame, b};
  }
  return out;
}

class Tracker {
 public:
  Tracker(const SegmentRelocator& relocator, const SonarLog& log, int first, int last, const TrackConfig& config)
      : relocator_(relocator), log_(log), first_(first), last_(last), config_(config) {
    config_.beam.min_range = log.min_range;
    config_.beam.max_range = log.max_range;
    config_.validate();
  }

  TrackResult run(const TrackObserver& observer) {
    const int n = last_ - first_ + 1;
    status_.assign(n, TrackStatus::Lost);
    best_.assign(n, std::nullopt);
    count_.assign(n, 0);
    locked_by_.assign(n, -1);
    for (int k = first_; k <= last_; ++k) {
      if (k > first_) advance(k);
      const bool locked_before = k > first_ && status_[k - 1 - first_] == TrackStatus::Locked;
      // Seeds come from segments that do not overlap: each search sees returns the last did not.
      // While locked, a search runs only when the lock explains less than the right place would.
      const Hypothesis* best = alive_.empty() ? nullptr : &pool_[alive_.front()];
      const bool fits = best && best->fit.sum() >= -config_.fit_margin;
      const bool falls_short = !best || best->fit.shortfall() > config_.search_shortfall;
      const bool due = k - last_seed_ >= config_.window;
      if (locked_before ? falls_short && due : !fits || due) {
        if (locked_before && best) twin(k);  // a cheap local rival first, then the global search
        if (seed(k)) last_seed_ = k;
      }
      decide(k, locked_before);
      if (observer) observer(k - first_ + 1, n);
    }
    return smooth();
  }

 private:
  void best_first() {
    std::sort(alive_.begin(), alive_.end(), [&](int a, int b) { return pool_[a].score > pool_[b].score; });
  }
  Eigen::Matrix3d seed_cov() const { return config_.seed_sigma.cwiseProduct(config_.seed_sigma).asDiagonal(); }

  // A belief carried by the odometry from frame `from` to frame `to` (either way) and updated by
  // frame `to`'s returns: its prior there and the update.
  std::pair<PoseBelief, FrameUpdate> carry(const PoseBelief& belief, int from, int to) {
    std::vector<double> ranges;
    const PoseBelief prior = predict(belief, odometry_step(log_, from, to), config_.odometry);
    ++stats_.updates;
    return {prior, update(relocator_.relocator().scene(), prior, returns_of(log_, to, ranges), config_.beam)};
  }

  // Moves every live hypothesis to frame k and lets frame k's returns score and update it. On
  // a map with free space (geometry/ground.h), a hypothesis the odometry carries through a wall
  // is dropped, and one carried onto ground the map never saw goes on by odometry alone: the
  // map can neither confirm nor refute it there, so it is scored as the best hypothesis the map
  // can score is, and it is not locked until it is back: a look-alike of the right place stays
  // a rival while the right place is off the map. (Keeping instead the fit it had on the map, a
  // look-alike 7 m away locked 65 of 240 frames wrong in the drive of tests/pipeline/track_test.cc.)
  void advance(int k) {
    const Pose2 delta = odometry_step(log_, k - 1, k);
    std::vector<double> ranges;
    const FrameReturns frame = returns_of(log_, k, ranges);
    const Ground& ground = relocator_.relocator().scene().ground();
    std::vector<int> moved;
    double best_on_map = -std::numeric_limits<double>::infinity();
    for (int id : alive_) {
      Hypothesis& h = pool_[id];
      const PoseBelief prior = predict(h.belief(), delta, config_.odometry);
      const Eigen::Vector2d p = prior.pose.translation();
      if (!ground.holds(p)) {
        if (ground.crosses_wall(h.anchor, p)) continue;  // through a wall: no place it can be
        h.off_map = true;
        h.anchor = p;
        h.history.push_back({k, prior, prior});
        moved.push_back(id);
        continue;
      }
      const FrameUpdate u = update(relocator_.relocator().scene(), prior, frame, config_.beam);
      ++stats_.updates;
      h.off_map = false;
      if (ground.at(p) == GroundCell::Free) h.anchor = p;
      h.score += u.log_likelihood;
      best_on_map = std::max(best_on_map, u.log_likelihood);
      h.fit.push(u, config_.fit_frames);
      h.history.push_back({k, prior, u.posterior});
      moved.push_back(id);
    }
    for (int id : moved)
      if (pool_[id].off_map) pool_[id].score += std::isfinite(best_on_map) ? best_on_map : 0.0;
    alive_ = std::move(moved);
    // Merge hypotheses that agree (the better keeps its history), drop the inconsistent and
    // those far behind, keep the strongest few.
    best_first();
    std::vector<int> kept;
    for (int id : alive_) {
      const Hypothesis& h = pool_[id];
      if (h.fit.sum() < -2.0 * config_.fit_margin) continue;
      if (!kept.empty() && h.score < pool_[kept.front()].score - config_.prune_margin) continue;
      const auto same = std::find_if(kept.begin(), kept.end(), [&](int o) {
        return same_place(pool_[o].belief().pose, h.belief().pose, config_);
      });
      if (same != kept.end()) {  // one place: what confirmed either confirmed it
        pool_[*same].confirmed = std::max(pool_[*same].confirmed, h.confirmed);
        continue;
      }
      if (static_cast<int>(kept.size()) < config_.max_hypotheses) kept.push_back(id);
    }
    alive_ = std::move(kept);
  }

  // A wide twin of the best hypothesis: its belief W frames ago with a seed's spread, carried
  // over those frames again. If the lock has slid, the wider gate lets the returns pull the twin
  // back to the place (a rival the global search, needing a place a segment can tell apart, may
  // not find); if not, the twin merges with the lock. It is born as any later hypothesis is.
  void twin(int k) {
    const int from = std::max(first_, k - config_.window);
    const std::vector<Step>& h = pool_[alive_.front()].history;
    const auto start = std::find_if(h.begin(), h.end(), [&](const Step& st) { return st.frame == from; });
    if (start == h.end()) return;
    Hypothesis t;
    t.id = static_cast<int>(pool_.size());
    PoseBelief belief = start->posterior;
    belief.cov = seed_cov();
    t.history.push_back({from, belief, belief});
    for (int j = from + 1; j <= k; ++j) {
      const auto [prior, u] = carry(t.belief(), j - 1, j);
      t.fit.push(u, config_.fit_frames);
      t.history.push_back({j, prior, u.posterior});
    }
    t.score = pool_[alive_.front()].score - config_.birth_penalty;  // as any hypothesis born later
    t.anchor = t.belief().pose.translation();
    pool_.push_back(std::move(t));
    alive_.push_back(pool_.back().id);
    best_first();
  }

  // Hypotheses from the search over the segment ending at frame k. False if too few frames.
  bool seed(int k) {
    const int from = std::max(first_, k - config_.window + 1);
    if (k - from + 1 < std::min(config_.window, 2) && k < last_) return false;
    const std::vector<Observation> obs = observations(log_, from, k);
    const double t0 = cpu_ms();
    const RelocationResult r = relocator_.hypotheses(obs);
    stats_.search_cpu_ms += cpu_ms() - t0;
    ++stats_.searches;
    const double best = alive_.empty() ? 0.0 : pool_[alive_.front()].score;
    int taken = 0;
    for (const Solution& s : r.solutions) {
      if (taken == config_.seed_solutions) break;
      const auto known = std::find_if(alive_.begin(), alive_.end(),
                                      [&](int o) { return same_place(pool_[o].belief().pose, s.pose, config_); });
      if (known != alive_.end()) {
        ++pool_[*known].confirmed;  // an independent segment found it again
        continue;
      }
      Hypothesis h;
      h.id = static_cast<int>(pool_.size());
      h.score = alive_.empty() ? 0.0 : best - config_.birth_penalty;
      PoseBelief b;
      b.pose = s.pose;
      b.cov = seed_cov();
      h.history.push_back({k, b, b});
      h.anchor = b.pose.translation();
      pool_.push_back(std::move(h));
      alive_.push_back(pool_.back().id);
      ++taken;
    }
    best_first();
    if (static_cast<int>(alive_.size()) > config_.max_hypotheses) alive_.resize(config_.max_hypotheses);
    return true;
  }

  // Frame k's forward status: locked when the best leads every rival by the margin (a lock
  // holds down to unlock_margin) and has been carried far enough to have met the evidence.
  void decide(int k, bool locked_before) {
    const int i = k - first_;
    count_[i] = static_cast<int>(alive_.size());
    if (alive_.empty()) {
      status_[i] = TrackStatus::Lost;
      return;
    }
    const Hypothesis& b = pool_[alive_.front()];
    best_[i] = b.belief();
    const double rival = alive_.size() > 1 ? pool_[alive_[1]].score : -std::numeric_limits<double>::infinity();
    // The lock holds while the best is the place that held it (a twin that merged with it is).
    const bool was_this =
        locked_before &&
        (locked_by_[i - 1] == b.id || same_place(pool_[locked_by_[i - 1]].belief().pose, b.belief().pose, config_));
    const double margin = was_this ? config_.unlock_margin : config_.lock_margin;
    // Off the map, only the odometry speaks for it: not a lock.
    const bool consistent = b.fit.sum() >= -config_.fit_margin && !b.off_map;
    const bool locks =
        consistent && sure(b.belief(), config_) && b.score - rival >= margin && (was_this || b.confirmed >= 1);
    status_[i] = locks ? TrackStatus::Locked : TrackStatus::Ambiguous;
    if (locks) {
      locked_by_[i] = b.id;
      if (stats_.online_first_lock < 0) stats_.online_first_lock = k;
    }
  }

  // A locked hypothesis tracked back from its smoothed belief at frame `from` (where its lock
  // starts), as far as its returns fit as the right place's would.
  std::vector<std::pair<int, PoseBelief>> back_from(PoseBelief belief, int from) {
    std::vector<std::pair<int, PoseBelief>> out;
    RecentFit fit;
    for (int j = from - 1; j >= first_; --j) {
      const FrameUpdate u = carry(belief, j + 1, j).second;
      fit.push(u, config_.fit_frames);
      if (fit.sum() < -config_.fit_margin || fit.shortfall() > config_.search_shortfall) break;
      belief = u.posterior;
      out.push_back({j, belief});
    }
    return out;
  }

  TrackResult smooth() {
    const int n = last_ - first_ + 1;
    // Every stretch of frames locked by one hypothesis gives that hypothesis's smoothed
    // trajectory, from before its birth (tracked back) to the stretch's end.
    struct Estimate {
      int source;
      PoseBelief belief;
    };
    std::vector<std::vector<Estimate>> estimates(n);
    int sources = 0;
    for (int i = 0; i < n;) {
      if (status_[i] != TrackStatus::Locked) {
        ++i;
        continue;
      }
      int end = i;
      while (end + 1 < n && status_[end + 1] == TrackStatus::Locked && locked_by_[end + 1] == locked_by_[i]) ++end;
      const Hypothesis& h = pool_[locked_by_[i]];
      // Its smoothed history over the stretch: before the lock its own estimates came from a wide
      // prior and may hold wrong matches, so those frames are tracked back from the lock instead.
      auto own = smoothed(log_, h.history, first_ + end);
      own.erase(own.begin(),
                std::find_if(own.begin(), own.end(), [&](const auto& fb) { return fb.first >= first_ + i; }));
      for (const auto& [frame, b] : own) estimates[frame - first_].push_back({sources, b});
      if (!own.empty())
        for (const auto& [frame, b] : back_from(own.front().second, own.front().first))
          estimates[frame - first_].push_back({sources, b});
      ++sources;
      i = end + 1;
    }
    TrackResult result;
    result.stats = stats_;
    result.frames.resize(n);
    for (int i = 0; i < n; ++i) {
      TrackFrame& f = result.frames[i];
      f.frame = first_ + i;
      f.t = log_.frames[first_ + i].t;
      f.hypotheses = count_[i];
      const std::vector<Estimate>& e = estimates[i];
      if (e.empty()) {
        f.status = status_[i] == TrackStatus::Locked ? TrackStatus::Ambiguous : status_[i];
        if (best_[i]) f.pose = best_[i]->pose;
        continue;
      }
      // The stretch nearest after (or around) the frame speaks for it; every other lock that
      // reaches it must agree.
      const Estimate& chosen = *std::min_element(
          e.begin(), e.end(), [](const Estimate& a, const Estimate& b) { return a.source < b.source; });
      const bool agree = std::all_of(e.begin(), e.end(), [&](const Estimate& o) {
        return same_place(o.belief.pose, chosen.belief.pose, config_);
      });
      f.pose = chosen.belief.pose;
      if (agree && sure(chosen.belief, config_)) {
        f.status = TrackStatus::Locked;
        f.sigma = in_the_map(chosen.belief, config_).diagonal().cwiseMax(0.0).cwiseSqrt();
        f.hypotheses = std::max(1, status_[i] == TrackStatus::Locked ? count_[i] : 1);
      } else {
        f.status = TrackStatus::Ambiguous;
        f.hypotheses = std::max<int>(count_[i], static_cast<int>(e.size()));
      }
    }
    return result;
  }

  const SegmentRelocator& relocator_;
  const SonarLog& log_;
  const int first_, last_;
  TrackConfig config_;
  std::vector<Hypothesis> pool_;  // every hypothesis ever made, by id
  std::vector<int> alive_;        // the live ones, best first
  int last_seed_ = -1000000;      // the frame of the last search
  std::vector<TrackStatus> status_;
  std::vector<std::optional<PoseBelief>> best_;
  std::vector<int> count_;
  std::vector<int> locked_by_;  // the hypothesis holding the lock, where forward-locked
  TrackStats stats_;
};

}  // namespace

const char* to_string(TrackStatus s) {
  switch (s) {
    case TrackStatus::Locked:
      return "locked";
    case TrackStatus::Ambiguous:
      return "ambiguous";
    case TrackStatus::Lost:
      return "lost";
  }
  return "lost";
}

bool TrackConfig::sure(const Eigen::Matrix3d& cov) const {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> xy(cov.topLeftCorner<2, 2>());
  return std::sqrt(std::max(xy.eigenvalues().maxCoeff(), 0.0)) <= lock_sigma.x() &&
         std::sqrt(std::max(cov(2, 2), 0.0)) <= lock_sigma.y();
}

void TrackConfig::validate() const {
  beam.validate();
  if (window < 1) throw ConfigError("track: window must be at least 1 frame");
  if (seed_solutions < 1) throw ConfigError("track: seed_solutions must be at least 1");
  if (!(seed_sigma.minCoeff() > 0.0) || !seed_sigma.allFinite()) throw ConfigError("track: seed_sigma must be > 0");
  if (!(lock_margin > 0.0 && unlock_margin > 0.0 && unlock_margin <= lock_margin))
    throw ConfigError("track: margins must satisfy 0 < unlock_margin <= lock_margin");
  if (!(birth_penalty >= 0.0) || !(prune_margin > lock_margin))
    throw ConfigError("track: birth_penalty must be >= 0 and prune_margin > lock_margin");
  if (!(fit_margin > 0.0) || fit_frames < 1) throw ConfigError("track: fit_margin > 0 and fit_frames >= 1 are needed");
  if (!std::isfinite(search_shortfall)) throw ConfigError("track: search_shortfall must be finite");
  if (!(lock_sigma.minCoeff() > 0.0)) throw ConfigError("track: lock_sigma must be > 0");
  if (!(merge_xy > 0.0 && merge_theta > 0.0)) throw ConfigError("track: merge tolerances must be > 0");
  if (max_hypotheses < 1) throw ConfigError("track: max_hypotheses must be at least 1");
}

TrackResult track(const SegmentRelocator& relocator, const SonarLog& log, int first, int last,
                  const TrackConfig& config, const TrackObserver& observer) {
  if (log.frames.empty()) throw InputError("the log has no frames");
  if (first < 0 || last >= static_cast<int>(log.frames.size()) || first > last)
    throw InputError("frames " + std::to_string(first) + ":" + std::to_string(last) +
                     " are not in the log (0:" + std::to_string(log.frames.size() - 1) + ")");
  Tracker tracker(relocator, log, first, last, config);
  return tracker.run(observer);
}

}  // namespace echoloc
