#include "relocation/calibrate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "geometry/errors.h"
#include "geometry/sonar_model.h"

namespace echoloc {
namespace {

constexpr TargetType kTypes[] = {TargetType::Plane, TargetType::Corner, TargetType::Edge, TargetType::Cylinder};

struct Candidate {
  int target;
  int type;       // TargetType as an index
  double offset;  // |theta_t - theta_s|, radians
  double range;   // predicted
};

// One sensor of one frame with truth: its candidates, nearest first, and its return.
struct Reading {
  std::vector<Candidate> candidates;
  double range = 0.0;
  bool heard = false;  // a return within the range limits
  int matched = -1;    // index into candidates
};

// Bernoulli log-likelihood of h successes in n at their own rate.
double bernoulli(double h, double n) {
  if (n <= 0.0) return 0.0;
  const double p = h / n;
  double ll = 0.0;
  if (h > 0.0) ll += h * std::log(p);
  if (n - h > 0.0) ll += (n - h) * std::log(1.0 - p);
  return ll;
}

struct Step {
  double half = 0.0, inside = 0.0;
  long long events = 0;
};

// The half cone that best splits (offset, heard) events into a heard rate inside above the one
// outside (maximum likelihood over the gaps between distinct offsets).
Step fit_step(std::vector<std::pair<double, bool>> events, double cap) {
  std::sort(events.begin(), events.end());
  const std::size_t n = events.size();
  std::vector<double> hits(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) hits[k + 1] = hits[k] + (events[k].second ? 1.0 : 0.0);
  Step best;
  best.events = static_cast<long long>(n);
  double best_ll = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k <= n; ++k) {
    if (k < n && events[k].first == events[k - 1].first) continue;
    const double in = static_cast<double>(k), out = static_cast<double>(n - k);
    const double hin = hits[k], hout = hits[n] - hits[k];
    if (out > 0.0 && hin / in <= hout / out) continue;  // inside must be heard more often
    const double ll = bernoulli(hin, in) + bernoulli(hout, out);
    if (ll > best_ll) {
      best_ll = ll;
      best.half = k < n ? 0.5 * (events[k - 1].first + events[k].first) : cap;
      best.inside = hin / in;
    }
  }
  return best;
}

struct Residual {
  double range, error;
};

double noise_nll(const std::vector<Residual>& rs, double s0, double k) {
  double sum = 0.0;
  for (const Residual& r : rs) {
    const double s = s0 + k * r.range;
    sum += std::log(s) + 0.5 * r.error * r.error / (s * s);
  }
  return sum;
}

// Golden-section minimum of f on [lo, hi].
template <class F>
double golden(F f, double lo, double hi, int iterations = 60) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < iterations; ++i) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + g * (b - a), fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

// Maximum likelihood sigma0 and k of sigma(R) = sigma0 + k R (k >= 0, sigma0 > 0).
std::pair<double, double> fit_noise(const std::vector<Residual>& rs) {
  const auto s0_for = [&](double k) { return golden([&](double s0) { return noise_nll(rs, s0, k); }, 1e-5, 1.0); };
  const double k = golden([&](double k) { return noise_nll(rs, s0_for(k), k); }, 0.0, 0.2, 40);
  return {s0_for(k), k};
}

}  // namespace

void CalibrationConfig::validate() const {
  prior.validate();
  if (min_returns < 2) throw ConfigError("calibrate: min_returns must be at least 2");
  if (!(search_half > 0.0 && search_half <= 0.5 * std::numbers::pi))
    throw ConfigError("calibrate: search_half must be in (0, 90] degrees");
  if (!(search_gate > 0.0) || !(search_gate_per_metre >= 0.0))
    throw ConfigError("calibrate: the search gate must be positive");
  if (!(min_range >= 0.0 && max_range > min_range)) throw ConfigError("calibrate: bad range limits");
}

Calibration calibrate(const Scene& scene, const SonarLog& log, const CalibrationConfig& config) {
  config.validate();
  Calibration out;
  out.model = config.prior;
  std::array<int, 4> in_map{};
  for (const Target& t : scene.targets()) ++in_map[static_cast<int>(t.type)];

  // The candidates and returns of every sensor at every true pose.
  std::vector<Reading> readings;
  std::vector<int> near;
  for (const Frame& frame : log.frames) {
    if (!frame.truth) continue;
    ++out.frames;
    for (std::size_t i = 0; i < log.sensors.size(); ++i) {
      const Pose2 sensor = frame.truth->compose(log.sensors[i]);
      const Eigen::Vector2d s = sensor.translation();
      Reading r;
      if (frame.ranges[i] && *frame.ranges[i] >= config.min_range && *frame.ranges[i] <= config.max_range) {
        r.heard = true;
        r.range = *frame.ranges[i];
        ++out.returns;
      }
      near.clear();
      Eigen::AlignedBox2d box(s);
      box.min().array() -= config.max_range;
      box.max().array() += config.max_range;
      scene.query(box, near);
      for (int t : near) {
        const Target& target = scene.targets()[t];
        const Prediction p = reflection(s, target);
        if (!p.visible() || p.range < config.min_range || p.range > config.max_range) continue;
        const Eigen::Vector2d d = p.point - s;
        const double offset = std::abs(wrap_angle(std::atan2(d.y(), d.x()) - sensor.theta));
        if (offset > config.search_half || scene.occluded(s, p.point, t)) continue;
        r.candidates.push_back({t, static_cast<int>(target.type), offset, p.range});
      }
      std::sort(r.candidates.begin(), r.candidates.end(),
                [](const Candidate& a, const Candidate& b) { return a.range < b.range; });
      readings.push_back(std::move(r));
    }
  }
  if (out.frames == 0) throw InputError("no frame has a true pose: calibrate needs a log with truth");

  // Rounds: match (preferring candidates inside the current cones), fit the cones.
  SensorModel& m = out.model;
  for (int round = 0; round < 3; ++round) {
    std::array<std::vector<std::pair<double, bool>>, 4> events;
    for (Reading& r : readings) {
      r.matched = -1;
      if (r.heard) {
        const double gate = config.search_gate + config.search_gate_per_metre * r.range;
        double best[2] = {gate, gate};  // [0]: inside the current cone, [1]: any
        int pick[2] = {-1, -1};
        for (std::size_t c = 0; c < r.candidates.size(); ++c) {
          const Candidate& x = r.candidates[c];
          const double e = std::abs(x.range - r.range);
          const int k = round > 0 && x.offset <= 0.5 * m.types[x.type].cone ? 0 : 1;
          for (int j = k; j < 2; ++j)
            if (e <= best[j]) best[j] = e, pick[j] = static_cast<int>(c);
        }
        r.matched = pick[0] >= 0 ? pick[0] : pick[1];
      }
      // Nearest first until the one heard: the receiver stops at the first echo it hears.
      for (std::size_t c = 0; c < r.candidates.size(); ++c) {
        const Candidate& x = r.candidates[c];
        const bool heard = static_cast<int>(c) == r.matched;
        events[x.type].emplace_back(x.offset, heard);
        if (heard) break;
      }
    }
    for (TargetType t : kTypes) {
      const int k = static_cast<int>(t);
      if (!config.fit[k] || in_map[k] == 0 || events[k].empty()) continue;
      const Step step = fit_step(events[k], config.search_half);
      if (step.half <= 0.0) continue;
      m.types[k].cone = std::min(2.0 * step.half, std::numbers::pi * (1.0 - 1e-9));
      m.types[k].detection = step.inside;
      out.types[k].events = step.events;
      out.types[k].fitted = true;
    }
  }

  // Range noise from the matches inside their cones, trimmed at 4 sigma.
  std::vector<Residual> residuals;
  const auto gather = [&](bool trim) {
    residuals.clear();
    for (const Reading& r : readings) {
      if (r.matched < 0) continue;
      const Candidate& x = r.candidates[r.matched];
      if (x.offset > 0.5 * m.types[x.type].cone) continue;
      const double e = r.range - x.range;
      if (trim && std::abs(e) > 4.0 * m.sigma(x.range)) continue;
      residuals.push_back({x.range, e});
    }
  };
  gather(false);
  if (static_cast<int>(residuals.size()) < config.min_returns)
    throw InputError(std::to_string(residuals.size()) +
                     " returns match a target at their true poses, too few to fit the range noise (at least " +
                     std::to_string(config.min_returns) + ")");
  for (int round = 0; round < 4; ++round) {
    std::tie(m.sigma0, m.sigma_per_metre) = fit_noise(residuals);
    gather(true);
  }
  out.residuals = static_cast<long long>(residuals.size());
  out.matched = out.residuals;
  m.outlier_rate = out.returns > 0 ? std::min(0.999, 1.0 - double(out.matched) / double(out.returns)) : 0.0;

  // Per type: matched returns and their spread.
  std::array<double, 4> squares{};
  for (const Reading& r : readings) {
    if (r.matched < 0) continue;
    const Candidate& x = r.candidates[r.matched];
    const double e = r.range - x.range;
    if (x.offset > 0.5 * m.types[x.type].cone || std::abs(e) > 4.0 * m.sigma(x.range)) continue;
    ++out.types[x.type].returns;
    squares[x.type] += e * e;
  }
  for (TargetType t : kTypes) {
    const int k = static_cast<int>(t);
    TypeCalibration& c = out.types[k];
    c.cone = m.types[k].cone;
    c.detection = m.types[k].detection;
    c.spread = c.returns > 0 ? std::sqrt(squares[k] / double(c.returns)) : 0.0;
    if (config.fit[k] && in_map[k] > 0 && c.returns < config.min_returns)
      throw InputError(std::to_string(c.returns) + " returns of " + to_string(t) +
                       "s at their true poses, too few to fit their cone (at least " +
                       std::to_string(config.min_returns) + "; leave " + to_string(t) + "s out of --types)");
  }
  return out;
}

}  // namespace echoloc
