#pragma once
// Evaluation of relocation against the truth a log carries: every segment of W frames (stride
// S) is relocated and its solutions compared with the truth at the segment's last frame. The
// method is any callable giving a RelocationResult for frames first..last (the search of
// relocation/relocate.h, or a baseline), so methods are scored by one yardstick.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "data/sonar_log.h"
#include "pipeline/batch.h"
#include "pipeline/segment_relocation.h"
#include "relocation/relocate.h"

namespace echoloc {

struct EvaluationConfig {
  int window = 1;                                         // W frames per segment (1: single scans)
  int stride = 1;                                         // S frames between segment ends
  int first = 0, last = -1;                               // the frames evaluated (last < 0: to the log's end)
  double success_xy = 0.10;                               // metres: a solution this close to the truth is correct
  double success_theta = 5.0 * std::numbers::pi / 180.0;  // radians
  // A result that names one place (one solution, not ambiguous) this far off is a confident wrong
  // answer: the tracker's false-lock yardstick (evaluation/track_score.h).
  double wrong_xy = 1.0, wrong_theta = 10.0 * std::numbers::pi / 180.0;
};

struct SegmentOutcome {
  int first = 0, last = 0;
  int solutions = 0;
  int correct_rank = 0;                          // 1-based rank of the first correct solution, 0 if none
  double position_error = 0, heading_error = 0;  // of the top solution (NaN if none)
  double elapsed_ms = 0;                         // wall-clock time of the method's call
  double cpu_ms = 0;                             // CPU time of the process during the call (all threads)
  bool complete = true;
  bool one_place = false;        // one solution and not ambiguous: "here and nowhere else"
  bool one_place_wrong = false;  // ... and it is wrong (EvaluationConfig::wrong_xy, wrong_theta)
  RelocationResult result;       // what the method returned (for reports)
};

struct EvaluationSummary {
  int segments = 0, top1 = 0, top3 = 0, no_solution = 0, incomplete = 0;
  int one_place = 0, one_place_wrong = 0;  // results naming one place, and those wrong
  double median_position_error = 0, median_heading_error = 0;  // top-1, over segments with one
  double median_solutions = 0, mean_solutions = 0;
  double median_ms = 0, p95_ms = 0;
  double median_cpu_ms = 0, total_cpu_ms = 0;
};

// A method under evaluation: the result for the segment of frames first..last of the log.
using SegmentMethod = std::function<RelocationResult(int first, int last)>;

// The search of relocation/relocate.h over the observations of each segment.
SegmentMethod search_method(const Relocator& relocator, const SonarLog& log);
// Segment relocation (pipeline/segment_relocation.h): the local map for windows of frames.
SegmentMethod search_method(const SegmentRelocator& relocator, const SonarLog& log);

// Builds the search's per-map pairing index (Relocator::build_index) before any segment's
// clock starts, as MCL's table is built before its clock: both are per-map precomputation,
// reported beside the CPU time (index_build_ms, table_build_ms) rather than in it. Returns the
// milliseconds it took.
double prepare_search(const SegmentRelocator& relocator);

// Called after each segment: its outcome, segments done so far and in all (progress reports).
using SegmentObserver = std::function<void(const SegmentOutcome& outcome, int done, int total)>;

// One segment (frames span.first..span.last, pipeline/batch.h) relocated by `method` and
// scored against the truth at its last frame. Throws InputError if that frame lacks truth.
SegmentOutcome evaluate_segment(const SegmentMethod& method, const SonarLog& log, const EvaluationConfig& config,
                                const SegmentSpan& span);

// The segments evaluate() scores: segment_spans over frames first..last of the log, in log frame
// numbers. ConfigError for a range outside the log, or a bad window or stride.
std::vector<SegmentSpan> evaluation_spans(const SonarLog& log, const EvaluationConfig& config);

// evaluate_segment over every evaluation_spans(log, config), in order. Throws InputError if a
// frame used lacks truth, ConfigError for a bad range, window or stride.
std::vector<SegmentOutcome> evaluate(const SegmentMethod& method, const SonarLog& log, const EvaluationConfig& config,
                                     const SegmentObserver& observer = {});
EvaluationSummary summarize(const std::vector<SegmentOutcome>& outcomes);

// A readable table, and the same figures as JSON (with the per-segment list).
std::string summary_table(const std::string& title, const EvaluationSummary& s);
// The line under the search's table that reports prepare_search()'s time.
std::string index_line(double index_ms);
nlohmann::json summary_json(const EvaluationSummary& s, const std::vector<SegmentOutcome>& outcomes);

}  // namespace echoloc
