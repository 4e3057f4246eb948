#pragma once
// The six test environments of the thesis (chapter 4) as documented, generated approximations:
// the reference maps were tape-measured and are not available, so each generator builds a map
// with the dimensions and the kinds of features the thesis and the buildings describe. Walls are
// closed polygons with free_side set (maps/derive.h: counter-clockwise rooms, clockwise
// obstacles); corners and edges are derived from them; cylinders (pillars, columns) follow.
// Everything is deterministic (explicit tables and fixed seeds with a portable uniform draw), and
// coordinates are rounded to the millimetre, so the JSON form is reproducible; the shipped copies
// are maps/environments/<name>.json (see maps/environments/README.md).
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "maps/feature_map.h"

namespace echoloc {

struct Environment {
  FeatureMap map;  // name = the environment's name
  // Boxes covering the space a robot can stand in: first the main room or corridor, then the
  // openings off it (side corridors, lobbies, alcoves, vestibules; shallow door recesses are left
  // out). Boxes differ widely in area and may hold obstacles and pilasters: a pose sampler should
  // weight them by area and must reject poses near walls or outside the free polygon.
  std::vector<Eigen::AlignedBox2d> free;
  std::string description;  // what the map approximates, in a sentence or three
};

// "box", "museum", "building1", "building5", "lobby7", "infinite_corridor".
std::vector<std::string> environment_names();

// The named environment; throws ConfigError listing the valid names for an unknown name.
Environment make_environment(const std::string& name);

namespace environments {

// The 1.8 m x 2.4 m plywood box of Figure 1-1.
Environment box();
// MIT Compton Gallery: a 10 m x 10 m room with four pillars, four exhibit cases, door recesses.
Environment museum();
// About 60 m of the 2nd-floor corridor of building 1 (2.4 m wide, T-junction at the east end).
Environment building1();
// About 62 m of the 2nd-floor corridor of building 5 (2.9 m wide, structural pilasters, lounge).
Environment building5();
// Lobby 7: 20 m x 25 m with two rows of four large columns, entrances and corridor stubs.
Environment lobby7();
// A coarse 250 m model of the 2nd floor of buildings 1 to 11 along the Infinite Corridor.
Environment infinite_corridor();

}  // namespace environments
}  // namespace echoloc
