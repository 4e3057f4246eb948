#pragma once
// The plots of the evaluation report (report.h) as SVG: how each segment came out along the log,
// and the distribution of top-1 errors against the success threshold.
#include <string>
#include <vector>

#include <pugixml.hpp>

#include "evaluation/evaluate.h"

namespace echoloc {

// How a segment came out: the top solution correct, a lower one correct, none correct, none.
enum class Outcome { Top1, LowerRank, Wrong, NoSolution };
Outcome outcome(const SegmentOutcome& o);
const char* to_string(Outcome o);  // "top-1", "lower rank", "wrong", "no solution"
const char* colour(Outcome o);

// One bar per segment, in log order: its height the number of solutions, its colour the outcome.
pugi::xml_node outcome_plot(pugi::xml_node parent, const std::vector<SegmentOutcome>& outcomes);

// The fraction of `values` at most x (an empirical CDF) on a log-scale x axis over [lo, hi],
// with the success `threshold` marked; values outside the axis are counted at its ends.
pugi::xml_node cdf_plot(pugi::xml_node parent, const std::vector<double>& values, double threshold, double lo,
                        double hi, const std::string& x_label);

}  // namespace echoloc
