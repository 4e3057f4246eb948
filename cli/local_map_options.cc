#include "cli/local_map_options.h"

#include <algorithm>

#include "cli/defaults.h"

namespace echoloc {
namespace po = boost::program_options;

po::options_description LocalMapOptions::describe() {
  po::options_description d("Local map (fusion) options");
  // clang-format off
  d.add_options()
      ("beta-deg", defaulted(&beta_deg_), "visibility angle beta, full width, degrees (Eq. 3.2)")
      ("range-tolerance", defaulted(&c_.range_tolerance), "metres: a return agrees with a feature this close ...")
      ("range-tolerance-per-metre", defaulted(&c_.range_tolerance_per_metre),
       "... plus this much per metre of range ...")
      ("drift-per-metre", defaulted(&c_.drift_per_metre), "... plus this much per metre travelled since the return")
      ("max-range", po::value<double>(),
       "metres: longer returns are not fused (default: the smaller of 8 and the log's max_range)")
      ("min-support", defaulted(&c_.min_support), "fewest returns explained by a feature (>= 3)")
      ("min-view-baseline", defaulted(&c_.min_view_baseline), "metres: a feature's views must be spread this far");
  // clang-format on
  return d;
}

LocalMapConfig LocalMapOptions::config(const po::variables_map& vm, const SonarLog& log) const {
  LocalMapConfig c = c_;
  c.beta = beta_deg_ * LocalMapConfig::kDeg;
  c.max_range = vm.count("max-range") ? vm["max-range"].as<double>() : std::min(c.max_range, log.max_range);
  return c;
}

}  // namespace echoloc
