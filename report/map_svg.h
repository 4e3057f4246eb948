#pragma once
// A minimal SVG picture of a feature map over the laser points it was extracted from (for
// `echoloc map extract --svg`): grey dots for the points (one per `dot` metres square), blue
// walls, red corners, orange edges, green cylinders; metres, y up. Internal to report/.
#include <span>
#include <string>

#include <pugixml.hpp>

#include "maps/feature_map.h"
#include "maps/scan_lines.h"

namespace echoloc {

// The map's features into an SVG in world coordinates (y flipped), `px` metres per pixel.
void draw_features(pugi::xml_node root, const FeatureMap& map, double px);

std::string map_svg(const FeatureMap& map, std::span<const ScanPoints> scans, double dot = 0.1);

}  // namespace echoloc
