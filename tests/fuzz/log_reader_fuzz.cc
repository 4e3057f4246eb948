// libFuzzer target: the echoloc-log/1 reader (data/sonar_log.h). Whatever the bytes, parse_log
// either throws InputError or returns a log that writes back into text read again as the same
// log, whose frames give finite observations (data/observations.h) with one sensor pose per
// echo. Anything else is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "data/observations.h"
#include "data/sonar_log.h"
#include "fuzz/check.h"
#include "geometry/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace echoloc;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  SonarLog log;
  try {
    log = parse_log(text, "fuzz input");
  } catch (const InputError& e) {
    fuzz::check_one_line(e.what(), "fuzz input: ");
    return 0;
  }
  FUZZ_CHECK(!log.sensors.empty() && !log.frames.empty());
  const std::string written = to_json(log);
  const SonarLog again = parse_log(written, "written log");  // an InputError here is a finding
  FUZZ_CHECK(to_json(again) == written);

  // Segments of up to 8 frames ending at each frame.
  const int frames = static_cast<int>(log.frames.size());
  for (int last = 0; last < frames && last < 64; ++last) {
    const int first = last >= 7 ? last - 7 : 0;
    for (const Observation& o : observations(log, first, last)) {
      FUZZ_CHECK(std::isfinite(o.sensor.x) && std::isfinite(o.sensor.y) && std::isfinite(o.sensor.theta));
      FUZZ_CHECK(std::isfinite(o.range) && o.range >= 0.0 && o.range <= log.max_range);
      FUZZ_CHECK(std::isfinite(o.travelled) && o.travelled >= 0.0);
      FUZZ_CHECK(o.frame >= first && o.frame <= last);
      FUZZ_CHECK(o.sensor_index >= 0 && o.sensor_index < static_cast<int>(log.sensors.size()));
    }
  }
  return 0;
}
