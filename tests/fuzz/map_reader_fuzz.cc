// libFuzzer target: the echoloc-map/1 reader (maps/feature_map.h). Whatever the bytes, parse_map
// either throws InputError or returns a map that writes back (to_json) into text it reads again
// as the same map (its free space too), and whose scene (the occlusion grid, derived wedges, the
// ground grown by its margin) can be built. Anything else (another exception, a crash, a
// sanitizer report, a failed check) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/check.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace echoloc;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  FeatureMap map;
  try {
    map = parse_map(text, "fuzz input");
  } catch (const InputError& e) {
    fuzz::check_one_line(e.what(), "fuzz input: ");
    return 0;
  }
  const std::string written = to_json(map);
  const FeatureMap again = parse_map(written, "written map");  // an InputError here is a finding
  FUZZ_CHECK(again.features.size() == map.features.size());
  FUZZ_CHECK(to_json(again) == written);
  FUZZ_CHECK(again.free_space.free_cells() == map.free_space.free_cells());
  const Scene scene = make_scene(map);
  FUZZ_CHECK(scene.targets().size() == map.features.size());
  return 0;
}
