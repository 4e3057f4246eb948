#pragma once
// Evaluation of relocation against the truth a log carries: every segment of W frames (stride
// S) is relocated and its solutions compared with the truth at the segment's last frame.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/sonar_log.h"
#include "relocation/relocate.h"

namespace echoloc {

struct EvaluationConfig {
  int window = 1;                  // W frames per segment (1: single scans)
  int stride = 1;                  // S frames between segment ends
  double success_xy = 0.10;        // metres: a solution this close to the truth is correct
  double success_theta = 5.0 * std::numbers::pi / 180.0;  // radians
};

struct SegmentOutcome {
  int first = 0, last = 0;
  int solutions = 0;
  int correct_rank = 0;  // 1-based rank of the first correct solution, 0 if none
  double position_error = 0, heading_error = 0;  // of the top solution (NaN if none)
  double elapsed_ms = 0;
  bool complete = true;
};

struct EvaluationSummary {
  int segments = 0, top1 = 0, top3 = 0, no_solution = 0, incomplete = 0;
  double median_position_error = 0, median_heading_error = 0;  // top-1, over segments with one
  double median_solutions = 0, mean_solutions = 0;
  double median_ms = 0, p95_ms = 0;
};

// Throws InputError if a frame used lacks truth, ConfigError for a bad window or stride.
std::vector<SegmentOutcome> evaluate(const Relocator& relocator, const SonarLog& log, const EvaluationConfig& config);
EvaluationSummary summarize(const std::vector<SegmentOutcome>& outcomes);

// A readable table, and the same figures as JSON (with the per-segment list).
std::string summary_table(const std::string& title, const EvaluationSummary& s);
nlohmann::json summary_json(const EvaluationSummary& s, const std::vector<SegmentOutcome>& outcomes);

}  // namespace echoloc
