#pragma once
// A tracked drive as SVG (`echoloc track --svg F`): the map, the true path (dashed green, where
// the log has truth), every frame's pose coloured by its status (locked blue, ambiguous orange;
// a locked frame more than 1 m or 10 deg from the truth red), and a ring where the forward pass
// first locked.
#include <string>

#include "data/sonar_log.h"
#include "maps/feature_map.h"
#include "pipeline/track.h"

namespace echoloc {

std::string track_svg(const FeatureMap& map, const SonarLog& log, const TrackResult& track);

}  // namespace echoloc
