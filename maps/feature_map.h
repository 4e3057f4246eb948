#pragma once
// The feature map as users see it: planes, corners, edges and cylinders with optional ids,
// and its `echoloc-map/1` JSON form (../FORMATS.md). Readers validate and throw InputError
// with a message naming the source, the feature index and the problem.
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geometry/ground.h"
#include "geometry/scene.h"
#include "geometry/target.h"

namespace echoloc {

// A feature's optional "id": absent, an integer or a string (kept as written).
using FeatureId = std::variant<std::monostate, std::int64_t, std::string>;

struct Feature {
  Target target;  // geometry; `wedge` is left empty here and derived by Scene
  FeatureId id;
};

struct FeatureMap {
  std::string name;
  std::vector<Feature> features;
  // Where the robot can stand, when the map knows it (optional key "free_space": an occupancy
  // grid's free, occupied and unknown cells); empty otherwise.
  Ground free_space;
};

// Limits on what a reader accepts, so absurd input fails fast instead of exhausting memory.
struct MapLimits {
  std::size_t max_bytes = 64u << 20;  // file size
  std::size_t max_features = 200000;
  double max_coordinate = 1.0e6;  // metres, |x| and |y|
  std::size_t max_ground_cells = 25'000'000;  // "free_space" raster (as GridLimits::max_cells)
};

// Parses `text`; `source` names the input in error messages (usually the path).
FeatureMap parse_map(std::string_view text, const std::string& source, const MapLimits& limits = {});
FeatureMap read_map(const std::string& path, const MapLimits& limits = {});
std::string to_json(const FeatureMap& map);
void write_map(const FeatureMap& map, const std::string& path);

// The map in another frame: every point p goes to pose.transform(scale * p), radii and the free
// space's cells scale by `scale` (a map placed by `echoloc align`'s pose, and a grid whose
// stated resolution the data corrected: `echoloc map move`). Throws ConfigError unless pose is
// finite and scale > 0.
FeatureMap moved(const FeatureMap& map, const Pose2& pose, double scale = 1.0);

// How far a trial pose may stand from the map's free space and still be tried (the scene's
// ground is the free space grown by it, geometry/ground.h). 0.5 m: a trial pose comes from two
// returns before refinement, so it may lie a range tolerance or two off the robot, and a grid
// draws a wall a few cells thick; the robot's own true poses on the real Intel and CSAIL grids
// lie in a free cell in 99-100 % of the frames and within 0.13 m of one in all of them
// (docs/grid-relocation.md). The relocation's answers on those grids are the same as without
// free space, so the margin does not cut the right place away.
inline constexpr double kGroundMargin = 0.5;

// The scene of the map's targets; scene target i is feature i. Its ground is the map's free
// space grown by `ground_margin` (empty if the map has none).
Scene make_scene(const FeatureMap& map, double ground_margin = kGroundMargin);

}  // namespace echoloc
