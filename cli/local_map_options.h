#pragma once
// Command-line options for LocalMapConfig (local_mapping/config.h): the fusion of a segment's
// returns into a local feature map; angles in degrees. Internal to cli/.
#include <boost/program_options.hpp>

#include "data/sonar_log.h"
#include "local_mapping/config.h"

namespace echoloc {

class LocalMapOptions {
 public:
  boost::program_options::options_description describe();
  // The config from the parsed options; --max-range not given: the smaller of the default
  // and the log's max_range.
  LocalMapConfig config(const boost::program_options::variables_map& vm, const SonarLog& log) const;

 private:
  LocalMapConfig c_;
  double beta_deg_ = c_.beta / LocalMapConfig::kDeg;
};

}  // namespace echoloc
