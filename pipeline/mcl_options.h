#pragma once
// The Monte Carlo localization baseline on the command line: every MclConfig field as an option
// (`echoloc evaluate --method mcl|both`), the filter as a SegmentMethod, and the side-by-side
// report of search and MCL. Internal to pipeline/.
#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/sonar_log.h"
#include "maps/feature_map.h"
#include "pipeline/command.h"
#include "pipeline/evaluate.h"
#include "relocation/mcl.h"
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
  double beta_deg_ = 30.0, kld_bin_theta_deg_ = 10.0, cluster_theta_deg_ = 10.0;
  double plane_deg_ = 0.0, corner_deg_ = 40.0, edge_deg_ = 15.0, cylinder_deg_ = 0.0;
};

// MCL over each segment; adds the particles moved and weighted to *updates.
SegmentMethod mcl_method(const MonteCarloLocalizer& mcl, const SonarLog& log, long long* updates);

// One method's evaluation, for the report.
struct MethodRun {
  std::string name;
  std::vector<SegmentOutcome> outcomes;
  EvaluationSummary summary;
  double setup_ms = 0.0;          // per-map precomputation (index, table), not in cpu_ms
  long long particle_updates = 0;  // MCL only
  std::size_t table_bytes = 0;     // MCL only
};

// The MCL-specific lines under its summary table: setup time, table size, particle rate.
std::string mcl_details(const MethodRun& mcl, int particles);
// Search and MCL side by side: success rates, CPU time, and the CPU ratio.
std::string comparison_table(const MethodRun& search, const MethodRun& mcl);
nlohmann::json mcl_json_extras(const MethodRun& mcl, const MclConfig& config);

// `echoloc evaluate --method mcl|both`: evaluates MCL (and with "both" the search too) on the
// log and prints the tables, or one JSON object (`json`), to ctx.out.
int evaluate_baseline(const std::string& method, const MclConfig& mcl_config, const SegmentRelocator& relocator,
                      const FeatureMap& map, const SonarLog& log, const EvaluationConfig& ec,
                      const std::string& map_path, const std::string& log_path, bool json, Context& ctx);

}  // namespace echoloc
