// libFuzzer target: the result reader (pipeline/result_json.h, what `echoloc render --result`
// reads back). Whatever the bytes, parse_result throws InputError or returns a record with
// ordered frames, finite poses and non-negative counts, which converts against a shipped map
// (to_relocation_result) or is rejected with an InputError. Anything else is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/check.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"
#include "pipeline/result_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace echoloc;
  static const FeatureMap map = read_map(ECHOLOC_SOURCE_DIR "/tests/data/good-map.json");
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ResultRecord record;
  try {
    record = parse_result(text, "fuzz input");
  } catch (const InputError& e) {
    fuzz::check_one_line(e.what(), "fuzz input: ");
    return 0;
  }
  FUZZ_CHECK(record.first <= record.last && std::isfinite(record.elapsed_ms) && record.elapsed_ms >= 0.0);
  for (const SolutionRecord& s : record.solutions) {
    FUZZ_CHECK(std::isfinite(s.pose.x) && std::isfinite(s.pose.y) && std::isfinite(s.pose.theta));
    FUZZ_CHECK(s.matches >= 0 && std::isfinite(s.rms) && s.rms >= 0.0);
    for (const MatchRecord& m : s.matched) FUZZ_CHECK(m.feature >= 0 && std::isfinite(m.residual));
  }
  try {
    const RelocationResult r = to_relocation_result(record, map, {}, "fuzz input");
    FUZZ_CHECK(r.solutions.size() == record.solutions.size());
    for (const Solution& s : r.solutions)
      for (const Match& m : s.assignment) FUZZ_CHECK(m.target >= 0 && m.target < static_cast<int>(map.features.size()));
  } catch (const InputError& e) {
    fuzz::check_one_line(e.what(), "fuzz input: ");
  }
  return 0;
}
