#include "support/datasets.h"

namespace echoloc::testing {

Dataset shipped_dataset(const std::string& env, const std::string& kind) {
  const std::string root = ECHOLOC_SOURCE_DIR;
  Dataset d{read_map(root + "/maps/environments/" + env + ".json"),
            read_log(root + "/data/datasets/" + env + "-" + kind + ".json"),
            {}};
  d.config.min_range = d.log.min_range;
  d.config.max_range = d.log.max_range;
  return d;
}

}  // namespace echoloc::testing
