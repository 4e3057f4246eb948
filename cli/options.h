#pragma once
// Command-line options for the library config structs: every field of RelocationConfig, with
// its documented default, and the frame-range syntax A:B.
#include <optional>
#include <string>

#include <boost/program_options.hpp>

#include "data/sonar_log.h"
#include "pipeline/segment_relocation.h"
#include "relocation/config.h"

namespace echoloc {

// Options bound to a RelocationConfig; angles are given in degrees on the command line.
class RelocationOptions {
 public:
  boost::program_options::options_description describe();
  // The config from the parsed options; range limits not given come from the log.
  RelocationConfig config(const boost::program_options::variables_map& vm, const SonarLog& log) const;
  // How segments (several frames) are relocated.
  SegmentConfig segment() const;

 private:
  RelocationConfig c_;
  double beta_deg_ = 50.0, cluster_theta_deg_ = 10.0, bearing_sigma_deg_ = 14.43, angle_sigma_deg_ = 1.0;
  std::string loss_ = "huber";
  std::string segment_method_ = "local-map";
  double search_below_ = SegmentConfig{}.search_below;
  double search_margin_sigmas_ = SegmentConfig{}.search_margin_sigmas;
};

struct FrameRange {
  int first = 0, last = 0;
};

// "A:B" (inclusive) or a single frame index "K"; throws ConfigError on bad syntax.
FrameRange parse_frames(const std::string& text);

}  // namespace echoloc
