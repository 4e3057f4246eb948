#pragma once
// The feature map as users see it: planes, corners, edges and cylinders with optional ids,
// and its `echoloc-map/1` JSON form (../FORMATS.md). Readers validate and throw InputError
// with a message naming the source, the feature index and the problem.
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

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
};

// Limits on what a reader accepts, so absurd input fails fast instead of exhausting memory.
struct MapLimits {
  std::size_t max_bytes = 64u << 20;  // file size
  std::size_t max_features = 200000;
  double max_coordinate = 1.0e6;  // metres, |x| and |y|
};

// Parses `text`; `source` names the input in error messages (usually the path).
FeatureMap parse_map(std::string_view text, const std::string& source, const MapLimits& limits = {});
FeatureMap read_map(const std::string& path, const MapLimits& limits = {});
std::string to_json(const FeatureMap& map);
void write_map(const FeatureMap& map, const std::string& path);

// The scene of the map's targets; scene target i is feature i.
Scene make_scene(const FeatureMap& map);

}  // namespace echoloc
