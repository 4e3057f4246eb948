#pragma once
// Results as the JSON of ../FORMATS.md (one object per relocation; batch writes JSON Lines),
// written, and read back strictly (render draws a result file).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "data/observations.h"
#include "maps/feature_map.h"
#include "relocation/solution.h"

namespace echoloc {

// {"first", "last", "solutions": [{"x", "y", "theta", "matches", "rms", ...}], "elapsed_ms",
//  "complete", "stats"}. Each solution lists its matched returns (frame, sensor, range,
// feature index and id when the map names it). `observations` may be empty (alignment).
nlohmann::json result_json(int first, int last, const RelocationResult& result, double elapsed_ms,
                           const FeatureMap& map, std::span<const Observation> observations);

// A result read back (one object as `echoloc relocate` or `align` prints it), as written: each
// matched return names its frame and sensor, not an index into the observations searched.
struct MatchRecord {
  int feature = 0;  // map feature index
  double residual = 0.0;
  int frame = -1, sensor = -1;  // a matched return, or -1 ...
  int local_feature = -1;       // ... a matched local-map feature (alignment)
};
struct SolutionRecord {
  Pose2 pose;
  int matches = 0;
  double rms = 0.0;
  int cluster_size = 1;
  std::vector<MatchRecord> matched;
};
struct ResultRecord {
  int first = -1, last = -1;  // the frames used; -1 when absent (alignment)
  std::vector<SolutionRecord> solutions;
  double elapsed_ms = 0.0;
  bool complete = true;
};

// Strict reader: InputError "<source>: <where>: <problem>" (where as "solution 2: matched 4")
// for malformed JSON, a non-object, wrong types, NaN or infinity, negative or non-integer counts
// and indices, frames out of order. Keys it does not know are ignored (the format may grow).
ResultRecord parse_result(std::string_view text, const std::string& source);
ResultRecord read_result(const std::string& path);

// The record as the search's RelocationResult over `observations` (the returns of frames
// first..last of the log it came from): each matched return becomes a Match indexing them.
// InputError naming `source` if a match names a feature outside `map` or a return that is not
// among the observations. Matches of local features (alignment) are left out, and so are
// matched returns when `observations` is empty (no log to find them in).
RelocationResult to_relocation_result(const ResultRecord& record, const FeatureMap& map,
                                      std::span<const Observation> observations, const std::string& source);

}  // namespace echoloc
