#pragma once
// The shipped datasets (maps/environments/<env>.json with data/datasets/<env>-<kind>.json,
// kind "scans" or "drive") and the relocation config their logs imply (range limits).
#include <string>

#include "data/sonar_log.h"
#include "maps/feature_map.h"
#include "relocation/config.h"

namespace echoloc::testing {

struct Dataset {
  FeatureMap map;
  SonarLog log;
  RelocationConfig config;  // defaults, with the log's min_range and max_range
};

Dataset shipped_dataset(const std::string& env, const std::string& kind);

}  // namespace echoloc::testing
