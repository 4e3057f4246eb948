#pragma once
// Results as the JSON of ../FORMATS.md (one object per relocation; batch writes JSON Lines).
#include <nlohmann/json.hpp>
#include <span>

#include "data/observations.h"
#include "maps/feature_map.h"
#include "relocation/solution.h"

namespace echoloc {

// {"first", "last", "solutions": [{"x", "y", "theta", "matches", "rms", ...}], "elapsed_ms",
//  "complete", "stats"}. Each solution lists its matched returns (frame, sensor, range,
// feature index and id when the map names it). `observations` may be empty (alignment).
nlohmann::json result_json(int first, int last, const RelocationResult& result, double elapsed_ms,
                           const FeatureMap& map, std::span<const Observation> observations);

}  // namespace echoloc
