#pragma once
// The evaluation report as one self-contained HTML file (no network: style, script and pictures
// inline): the summary table, how each segment came out along the log and the distribution of
// top-1 errors (plots.h), a table of every segment (sortable by any column, by a small inline
// script), and a picture (render.h) of each failure (top solution wrong, or none) and each
// ambiguous case (two or more solutions).
#include <string>
#include <utility>
#include <vector>

#include "data/sonar_log.h"
#include "evaluation/evaluate.h"
#include "maps/feature_map.h"
#include "report/render.h"

namespace echoloc {

struct ReportConfig {
  std::string title = "Echoloc evaluation";
  std::vector<std::pair<std::string, std::string>> details;  // (what, value) under the title: map, log, window...
  EvaluationConfig evaluation;                               // the success thresholds the outcomes were scored with
  RenderConfig render = pictures();                          // the pictures of failures and ambiguous cases
  int max_pictures = 100;                                    // pictures drawn at most (the first in log order)

  static RenderConfig pictures() {
    RenderConfig r;
    r.width = 720.0;
    return r;
  }
};

// The segments pictured: top solution not correct, or two or more solutions.
bool pictured(const SegmentOutcome& o);

// `outcomes` are evaluate()'s over `log` against `map`. Throws ConfigError for a bad config.
std::string html_report(const FeatureMap& map, const SonarLog& log, const std::vector<SegmentOutcome>& outcomes,
                        const ReportConfig& config);

}  // namespace echoloc
