#include "evaluation/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace echoloc {

SegmentMethod mcl_method(const MonteCarloLocalizer& mcl, const SonarLog& log, long long* updates) {
  return [&mcl, &log, updates](int first, int last) {
    MclResult r = mcl.localize(log, first, last);
    if (updates) *updates += r.particle_updates;
    return std::move(r.result);
  };
}

std::string mcl_details(const MethodRun& mcl, int particles) {
  char buf[512];
  const double rate = mcl.summary.total_cpu_ms > 0 ? mcl.particle_updates / (mcl.summary.total_cpu_ms / 1000.0) : 0.0;
  std::snprintf(buf, sizeof buf,
                "  particles                %d\n"
                "  particle updates         %.3g per second of CPU (%lld in all)\n"
                "  expected-range table     %.1f s to build, %.1f MB (once per map, not in the CPU times)\n",
                particles, rate, mcl.particle_updates, mcl.setup_ms / 1000.0, mcl.table_bytes / 1048576.0);
  return buf;
}

std::string comparison_table(const MethodRun& search, const MethodRun& mcl) {
  const EvaluationSummary &a = search.summary, &b = mcl.summary;
  auto cell = [](const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return std::string(buf);
  };
  auto pct = [](int n, int of) { return of ? 100.0 * n / of : 0.0; };
  auto row = [](const std::string& label, const std::string& left, const std::string& right) {
    std::string line = "  " + label;
    line.resize(std::max<std::size_t>(line.size() + 1, 27), ' ');
    line += left;
    line.resize(std::max<std::size_t>(line.size() + 1, 44), ' ');
    return line + right + "\n";
  };
  return "side by side\n" + row("method", search.name, mcl.name) +
         row("top-1 success", cell("%.1f %%", pct(a.top1, a.segments)), cell("%.1f %%", pct(b.top1, b.segments))) +
         row("top-3 success", cell("%.1f %%", pct(a.top3, a.segments)), cell("%.1f %%", pct(b.top3, b.segments))) +
         row("CPU per segment, median", cell("%.1f ms", a.median_cpu_ms), cell("%.1f ms", b.median_cpu_ms)) +
         row("CPU in all", cell("%.2f s", a.total_cpu_ms / 1000.0), cell("%.2f s", b.total_cpu_ms / 1000.0)) +
         "  CPU ratio (mcl / search) " + cell("%.1fx", a.total_cpu_ms > 0 ? b.total_cpu_ms / a.total_cpu_ms : NAN) +
         "\n";
}

nlohmann::json mcl_json_extras(const MethodRun& mcl, const MclConfig& c) {
  return {{"method", "mcl"},
          {"particles", c.particles},
          {"kld", c.kld},
          {"particle_updates", mcl.particle_updates},
          {"table_build_ms", mcl.setup_ms},
          {"table_bytes", mcl.table_bytes}};
}

}  // namespace echoloc
