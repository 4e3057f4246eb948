#pragma once
// The search and the Monte Carlo localization baseline (baselines/mcl/) scored side by side by
// one yardstick (evaluation/evaluate.h): the filter as a SegmentMethod, each method's run, and
// the comparison as text and JSON.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "baselines/mcl/mcl.h"
#include "data/sonar_log.h"
#include "evaluation/evaluate.h"

namespace echoloc {

// MCL over each segment; adds the particles moved and weighted to *updates.
SegmentMethod mcl_method(const MonteCarloLocalizer& mcl, const SonarLog& log, long long* updates);

// One method's evaluation, for the report.
struct MethodRun {
  std::string name;
  std::vector<SegmentOutcome> outcomes;
  EvaluationSummary summary;
  double setup_ms = 0.0;           // per-map precomputation (index, table), not in cpu_ms
  long long particle_updates = 0;  // MCL only
  std::size_t table_bytes = 0;     // MCL only
};

// The MCL-specific lines under its summary table: setup time, table size, particle rate.
std::string mcl_details(const MethodRun& mcl, int particles);
// Search and MCL side by side: success rates, CPU time, and the CPU ratio.
std::string comparison_table(const MethodRun& search, const MethodRun& mcl);
nlohmann::json mcl_json_extras(const MethodRun& mcl, const MclConfig& config);

}  // namespace echoloc
