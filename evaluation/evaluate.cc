#include "evaluation/evaluate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>

#include "data/observations.h"
#include "geometry/errors.h"

namespace echoloc {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

}  // namespace

SegmentMethod search_method(const Relocator& relocator, const SonarLog& log) {
  return [&relocator, &log](int first, int last) { return relocator.relocate(observations(log, first, last)); };
}

SegmentMethod search_method(const SegmentRelocator& relocator, const SonarLog& log) {
  return [&relocator, &log](int first, int last) { return relocator.relocate(observations(log, first, last)); };
}

double prepare_search(const SegmentRelocator& relocator) {
  const auto t0 = std::chrono::steady_clock::now();
  relocator.relocator().build_index();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

SegmentOutcome evaluate_segment(const SegmentMethod& method, const SonarLog& log, const EvaluationConfig& config,
                                const SegmentSpan& span) {
  const int last = span.last;
  if (last < 0 || last >= static_cast<int>(log.frames.size()))
    throw ConfigError("frame " + std::to_string(last) + " is outside the log");
  const std::optional<Pose2>& truth = log.frames[last].truth;
  if (!truth) throw InputError("frame " + std::to_string(last) + " has no truth to evaluate against");
  SegmentOutcome o;
  o.first = span.first;
  o.last = last;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  o.result = method(o.first, last);
  const RelocationResult& r = o.result;
  o.cpu_ms = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC;
  o.elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  o.complete = r.complete;
  o.solutions = static_cast<int>(r.solutions.size());
  o.position_error = o.heading_error = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < o.solutions; ++k) {
    const Pose2& p = r.solutions[k].pose;
    const double dxy = std::hypot(p.x - truth->x, p.y - truth->y), dth = std::abs(wrap_angle(p.theta - truth->theta));
    if (k == 0) {
      o.position_error = dxy;
      o.heading_error = dth;
    }
    if (o.correct_rank == 0 && dxy <= config.success_xy && dth <= config.success_theta) o.correct_rank = k + 1;
  }
  o.one_place = o.solutions == 1 && !r.ambiguous;
  o.one_place_wrong = o.one_place && !(o.position_error <= config.wrong_xy && o.heading_error <= config.wrong_theta);
  return o;
}

std::vector<SegmentSpan> evaluation_spans(const SonarLog& log, const EvaluationConfig& config) {
  const int frames = static_cast<int>(log.frames.size());
  const int last = config.last < 0 ? frames - 1 : config.last;
  if (config.first < 0 || config.first > last || last >= frames)
    throw ConfigError("frames " + std::to_string(config.first) + ".." + std::to_string(last) +
                      " are not within the log's " + std::to_string(frames) + " frames");
  std::vector<SegmentSpan> spans = segment_spans(last - config.first + 1, config.window, config.stride);
  for (SegmentSpan& s : spans) s.first += config.first, s.last += config.first;
  return spans;
}

std::vector<SegmentOutcome> evaluate(const SegmentMethod& method, const SonarLog& log, const EvaluationConfig& config,
                                     const SegmentObserver& observer) {
  const std::vector<SegmentSpan> spans = evaluation_spans(log, config);
  std::vector<SegmentOutcome> out;
  out.reserve(spans.size());
  for (const SegmentSpan& span : spans) {
    out.push_back(evaluate_segment(method, log, config, span));
    if (observer) observer(out.back(), static_cast<int>(out.size()), static_cast<int>(spans.size()));
  }
  return out;
}

EvaluationSummary summarize(const std::vector<SegmentOutcome>& outcomes) {
  EvaluationSummary s;
  std::vector<double> pos, head, sols, ms, cpu;
  for (const SegmentOutcome& o : outcomes) {
    ++s.segments;
    s.top1 += o.correct_rank == 1;
    s.top3 += o.correct_rank >= 1 && o.correct_rank <= 3;
    s.no_solution += o.solutions == 0;
    s.incomplete += !o.complete;
    s.one_place += o.one_place;
    s.one_place_wrong += o.one_place_wrong;
    if (o.solutions > 0) {
      pos.push_back(o.position_error);
      head.push_back(o.heading_error);
    }
    sols.push_back(o.solutions);
    ms.push_back(o.elapsed_ms);
    cpu.push_back(o.cpu_ms);
    s.total_cpu_ms += o.cpu_ms;
    s.mean_solutions += o.solutions;
  }
  if (s.segments > 0) s.mean_solutions /= s.segments;
  s.median_position_error = quantile(pos, 0.5);
  s.median_heading_error = quantile(head, 0.5);
  s.median_solutions = quantile(sols, 0.5);
  s.median_ms = quantile(ms, 0.5);
  s.p95_ms = quantile(ms, 0.95);
  s.median_cpu_ms = quantile(cpu, 0.5);
  return s;
}

std::string summary_table(const std::string& title, const EvaluationSummary& s) {
  auto pct = [&](int n) { return s.segments ? 100.0 * n / s.segments : 0.0; };
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "%s\n"
                "  segments                 %d\n"
                "  top-1 success            %d (%.1f %%)\n"
                "  top-3 success            %d (%.1f %%)\n"
                "  no solution              %d\n"
                "  one place named          %d, of them wrong (>1 m/10d) %d\n"
                "  median position error    %.3f m   (top-1)\n"
                "  median heading error     %.2f deg (top-1)\n"
                "  solutions per relocation median %.0f, mean %.2f\n"
                "  time per relocation      median %.1f ms, p95 %.1f ms\n"
                "  CPU time                 median %.1f ms, total %.1f s\n",
                title.c_str(), s.segments, s.top1, pct(s.top1), s.top3, pct(s.top3), s.no_solution,
                s.one_place, s.one_place_wrong,
                s.median_position_error, s.median_heading_error * 180.0 / std::numbers::pi, s.median_solutions,
                s.mean_solutions, s.median_ms, s.p95_ms, s.median_cpu_ms, s.total_cpu_ms / 1000.0);
  std::string out = buf;
  if (s.incomplete) out += "  incomplete (deadline)    " + std::to_string(s.incomplete) + "\n";
  return out;
}

std::string index_line(double index_ms) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "  pairing index            built in %.1f ms before the clock (per map)\n", index_ms);
  return buf;
}

nlohmann::json summary_json(const EvaluationSummary& s, const std::vector<SegmentOutcome>& outcomes) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json segs = nlohmann::json::array();
  for (const SegmentOutcome& o : outcomes)
    segs.push_back({{"first", o.first},
                    {"last", o.last},
                    {"solutions", o.solutions},
                    {"correct_rank", o.correct_rank},
                    {"position_error", num(o.position_error)},
                    {"heading_error", num(o.heading_error)},
                    {"elapsed_ms", o.elapsed_ms},
                    {"cpu_ms", o.cpu_ms},
                    {"complete", o.complete},
                    {"ambiguous", o.result.ambiguous}});
  return {{"segments", s.segments},
          {"top1", s.top1},
          {"top3", s.top3},
          {"top1_rate", s.segments ? double(s.top1) / s.segments : 0.0},
          {"top3_rate", s.segments ? double(s.top3) / s.segments : 0.0},
          {"no_solution", s.no_solution},
          {"incomplete", s.incomplete},
          {"one_place", s.one_place},
          {"one_place_wrong", s.one_place_wrong},
          {"median_position_error", num(s.median_position_error)},
          {"median_heading_error", num(s.median_heading_error)},
          {"median_solutions", num(s.median_solutions)},
          {"mean_solutions", s.mean_solutions},
          {"median_ms", num(s.median_ms)},
          {"p95_ms", num(s.p95_ms)},
          {"median_cpu_ms", num(s.median_cpu_ms)},
          {"total_cpu_ms", s.total_cpu_ms},
          {"per_segment", segs}};
}

}  // namespace echoloc
