// `echoloc evaluate --method mcl|both`: the Monte Carlo localization baseline scored by the same
// yardstick as the search (evaluation/evaluate.h), and both side by side.
#include <chrono>
#include <ostream>

#include "cli/mcl_options.h"

namespace echoloc {
namespace {

MethodRun run(const std::string& name, const SegmentMethod& method, const SonarLog& log, const EvaluationConfig& ec,
              const std::string& log_path) {
  MethodRun r;
  r.name = name;
  try {
    r.outcomes = evaluate(method, log, ec);
  } catch (const InputError& e) {
    throw InputError(log_path + ": " + e.what());
  }
  r.summary = summarize(r.outcomes);
  return r;
}

}  // namespace

int evaluate_baseline(const std::string& method, const MclConfig& mcl_config, const SegmentRelocator& relocator,
                      const FeatureMap& map, const SonarLog& log, const EvaluationConfig& ec,
                      const std::string& map_path, const std::string& log_path, bool json, Context& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  const MonteCarloLocalizer mcl(map, mcl_config);
  const double setup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  long long updates = 0;
  MethodRun filter = run("mcl", mcl_method(mcl, log, &updates), log, ec, log_path);
  filter.setup_ms = setup_ms;
  filter.particle_updates = updates;
  filter.table_bytes = mcl.map().table_bytes();
  MethodRun search;
  if (method == "both") {
    const double index_ms = prepare_search(relocator);
    search = run("search", search_method(relocator, log), log, ec, log_path);
    search.setup_ms = index_ms;
  }

  const std::string title = map_path + " / " + log_path + "  (window " + std::to_string(ec.window) + ", stride " +
                            std::to_string(ec.stride) + ")";
  if (json) {
    nlohmann::json m = summary_json(filter.summary, filter.outcomes);
    m.update(mcl_json_extras(filter, mcl_config));
    nlohmann::json j = {{"map", map_path}, {"log", log_path}, {"window", ec.window}, {"stride", ec.stride}};
    if (method == "both") {
      j["method"] = "both";
      j["search"] = summary_json(search.summary, search.outcomes);
      j["search"]["index_build_ms"] = search.setup_ms;
      j["mcl"] = m;
      j["cpu_ratio"] = search.summary.total_cpu_ms > 0
                           ? nlohmann::json(filter.summary.total_cpu_ms / search.summary.total_cpu_ms)
                           : nlohmann::json(nullptr);
    } else {
      j.update(m);
    }
    ctx.out << j.dump() << "\n";
  } else {
    if (method == "both")
      ctx.out << summary_table(title + "  search (Algorithm 1)", search.summary) << index_line(search.setup_ms) << "\n";
    ctx.out << summary_table(title + "  Monte Carlo localization", filter.summary)
            << mcl_details(filter, mcl_config.particles);
    if (method == "both") ctx.out << "\n" << comparison_table(search, filter);
  }
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

}  // namespace echoloc
