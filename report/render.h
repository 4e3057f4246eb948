#pragma once
// A picture of one relocation, as SVG (the thesis's viewer of the map, the sonar returns and the
// candidate poses, on paper): the map's planes, corners, edges and cylinders, each sonar return
// drawn as an arc of the visibility angle beta at its range from its sensor (Eq. 3.2), placed
// by a solution's pose; the returns the solution matched are highlighted and linked to the
// reflection point on their feature; every solution as a robot outline labelled with its rank;
// the truth; optionally a local map placed over the global one; a scale bar and a legend.
//
// The picture is in pixels (y up on the map, down on the page); line widths and marks grow with
// the scale but stay within a few pixels, so a 250 m corridor and a 2 m box both read.
#include <optional>
#include <span>
#include <string>

#include <Eigen/Geometry>
#include <pugixml.hpp>

#include "data/observations.h"
#include "maps/feature_map.h"
#include "relocation/solution.h"

namespace echoloc {

struct RenderConfig {
  double beta = 50.0 * std::numbers::pi / 180.0;  // visibility angle of the arcs, full width (Eq. 3.2)
  double width = 960.0;                           // pixels; the height follows the view
  double robot_radius = 0.26;                     // metres (a B21's ring radius)
  int max_solutions = 12;                         // robot outlines drawn, best first
  int returns_at = 1;                             // rank of the solution the returns hang from; 0: the truth
  std::optional<Eigen::AlignedBox2d> view;        // metres; default: the map, truth and solutions
  std::string title;                              // a line above the picture ("" for none)
};

// What one picture shows. Only the map is required.
struct RenderInput {
  const FeatureMap* map = nullptr;
  std::span<const Observation> observations;  // sensor poses in the robot frame (observations.h)
  const RelocationResult* result = nullptr;   // solutions best first; assignment indexes observations
  std::optional<Pose2> truth;                 // the robot's true pose, where the log has it
  const FeatureMap* local_map = nullptr;      // a local map, in its own frame, ...
  Pose2 local_pose;                           // ... drawn at this pose in the map frame
};

// The pose the returns hang from: the solution of rank config.returns_at, else the truth (also
// when returns_at is 0 or beyond the solutions); nullopt if neither exists.
std::optional<Pose2> returns_pose(const RenderInput& in, const RenderConfig& config);

// Appends the picture as an <svg> element to `parent` (a document, or an HTML element). Element
// classes name what they draw: plane, corner, edge, cylinder, return (matched returns also have
// class matched), link, solution, truth, local, scale, legend. Throws ConfigError for a bad
// config or input (no map, width <= 0, an empty view).
pugi::xml_node render_svg(pugi::xml_node parent, const RenderInput& in, const RenderConfig& config = {});

// A standalone SVG file's text.
std::string render_svg_document(const RenderInput& in, const RenderConfig& config = {});

}  // namespace echoloc
