#include "cli/options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "cli/defaults.h"
#include "geometry/errors.h"

namespace echoloc {
namespace po = boost::program_options;

po::options_description RelocationOptions::describe() {
  po::options_description d("Relocation (Algorithm 1) options");
  // clang-format off
  d.add_options()
      ("range-tolerance", defaulted(&c_.range_tolerance), "r_e, metres: |R_hat - R| <= r_e is a match (Eq. 3.3)")
      ("beta-deg", defaulted(&beta_deg_), "visibility angle beta, full width, degrees (Eq. 3.2)")
      ("min-matches", defaulted(&c_.min_matches), "N: fewest matched returns for a solution")
      ("delta", defaulted(&c_.delta), "Delta: keep solutions within Delta matches of the best")
      ("cluster-xy", defaulted(&c_.cluster_xy), "x_e = y_e, metres: clustering tolerance")
      ("cluster-theta-deg", defaulted(&cluster_theta_deg_), "theta_e, degrees: clustering tolerance")
      ("min-range", po::value<double>(), "metres; default: the log's min_range")
      ("max-range", po::value<double>(), "metres; default: the log's max_range")
      ("range-sigma", defaulted(&c_.range_sigma), "metres: range residual sigma at zero range, in refinement")
      ("range-sigma-per-metre", defaulted(&c_.range_sigma_per_metre),
       "range residual sigma grows by this much per metre of range")
      ("bearing-sigma-deg", defaulted(&bearing_sigma_deg_),
       "degrees: weight of each return's bearing (heading) in refinement")
      ("angle-sigma-deg", defaulted(&angle_sigma_deg_), "degrees: weight of leaving a cone in refinement")
      ("loss", defaulted(&loss_), "robust loss on range residuals: none, huber or cauchy")
      ("loss-scale", defaulted(&c_.loss_scale), "robust loss scale, in range sigmas")
      ("refine-rounds", defaulted(&c_.refine_rounds), "re-match and re-solve rounds in refinement")
      ("unique-features", po::bool_switch(&c_.unique_features), "each feature explains at most one return")
      ("max-solutions", defaulted(&c_.max_solutions), "return at most this many solutions (0: all)")
      ("deadline-ms", defaulted(&c_.deadline_ms),
       "stop searching after this many ms, reporting \"complete\": false (0: none)")
      ("threads", defaulted(&c_.threads), "threads (0: all cores); the result is the same for any count")
      ("segment-method", defaulted(&segment_method_),
       "segments: local-map (fuse a local map, align it, verify with every return) or search (the interpretation "
       "tree over every return)")
      ("search-below", defaulted(&search_below_),
       "segments (local-map): the share of the returns a right pose is expected to explain: below it (with "
       "confidence, --search-margin-sigmas) the interpretation tree searches every return, seeded with the "
       "hypotheses (0: never)")
      ("search-margin-sigmas", defaulted(&search_margin_sigmas_),
       "segments (local-map): Z, the confidence of the tests: the best pose's share p of the n returns less "
       "Z sqrt(p (1 - p) / n) must reach --search-below; a rival place within Z sqrt(m1 + m2) matches makes the "
       "segment ambiguous (0: the plain share)");
  // clang-format on
  return d;
}

RelocationConfig RelocationOptions::config(const po::variables_map& vm, const SonarLog& log) const {
  RelocationConfig c = c_;
  constexpr double deg = std::numbers::pi / 180.0;
  c.beta = beta_deg_ * deg;
  c.cluster_theta = cluster_theta_deg_ * deg;
  c.bearing_sigma = bearing_sigma_deg_ * deg;
  c.angle_sigma = angle_sigma_deg_ * deg;
  if (loss_ == "none")
    c.loss = RobustLoss::None;
  else if (loss_ == "huber")
    c.loss = RobustLoss::Huber;
  else if (loss_ == "cauchy")
    c.loss = RobustLoss::Cauchy;
  else
    throw ConfigError("--loss must be none, huber or cauchy, not '" + loss_ + "'");
  c.min_range = vm.count("min-range") ? vm["min-range"].as<double>() : log.min_range;
  c.max_range = vm.count("max-range") ? vm["max-range"].as<double>() : log.max_range;
  // The pairing index must reach across the log's own ring, whatever the robot's size.
  double spread = 0.0;
  for (const Pose2& a : log.sensors)
    for (const Pose2& b : log.sensors) spread = std::max(spread, std::hypot(a.x - b.x, a.y - b.y));
  if (spread > 100.0)
    throw InputError("the log's sensors are " + std::to_string(spread) + " m apart; at most 100 m is supported");
  c.max_sensor_spacing = std::max(c.max_sensor_spacing, spread);
  c.validate();
  return c;
}

SegmentConfig RelocationOptions::segment() const {
  SegmentConfig s;
  if (segment_method_ != "local-map" && segment_method_ != "search")
    throw ConfigError("--segment-method must be local-map or search, not '" + segment_method_ + "'");
  s.use_local_map = segment_method_ == "local-map";
  s.search_below = search_below_;
  s.search_margin_sigmas = search_margin_sigmas_;
  return s;
}

FrameRange parse_frames(const std::string& text) {
  auto number = [&](std::string_view s) {
    int v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < 0)
      throw ConfigError("frames '" + text + "' must be K or A:B with non-negative integers");
    return v;
  };
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    const int k = number(text);
    return {k, k};
  }
  const FrameRange r{number(std::string_view(text).substr(0, colon)), number(std::string_view(text).substr(colon + 1))};
  if (r.first > r.last) throw ConfigError("frames '" + text + "': the first frame comes after the last");
  return r;
}

}  // namespace echoloc
