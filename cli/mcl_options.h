#pragma once
// The Monte Carlo localization baseline on the command line: every MclConfig field as an option
// and `echoloc evaluate --method mcl|both`. Internal to cli/.
#include <string>
#include <vector>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "baselines/mcl/mcl.h"
#include "cli/command.h"
#include "data/sonar_log.h"
#include "evaluation/compare.h"
#include "maps/feature_map.h"
#include "relocation/relocate.h"

namespace echoloc {

// Options bound to an MclConfig; angles in degrees.
class MclOptions {
 public:
  boost::program_options::options_description describe();
  // The config from the parsed options; range limits from --min-range/--max-range if given,
  // else the log's.
  MclConfig config(const boost::program_options::variables_map& vm, const SonarLog& log) const;

 private:
  MclConfig c_;
  double beta_deg_ = 0.0, kld_bin_theta_deg_ = 10.0, cluster_theta_deg_ = 10.0;
  double plane_deg_ = 0.0, corner_deg_ = 0.0, edge_deg_ = 0.0, cylinder_deg_ = 0.0;
};

// The value of --method: search, mcl or both; throws UsageError for anything else.
std::string method_of(const boost::program_options::variables_map& vm);

// `echoloc evaluate --method mcl|both`: evaluates MCL (and with "both" the search too) on the
// log and prints the tables, or one JSON object (`json`), to ctx.out.
int evaluate_baseline(const std::string& method, const MclConfig& mcl_config, const SegmentRelocator& relocator,
                      const FeatureMap& map, const SonarLog& log, const EvaluationConfig& ec,
                      const std::string& map_path, const std::string& log_path, bool json, Context& ctx);

}  // namespace echoloc
