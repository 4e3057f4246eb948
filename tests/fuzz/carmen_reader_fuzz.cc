// libFuzzer target: the CARMEN reader (data/carmen.h), on plain text (parse_carmen) and, for
// inputs starting with the gzip magic bytes, through a file (read_carmen, zlib). Whatever the
// bytes, it throws InputError or returns scans with finite poses and ranges, and times that
// never step backwards within a stream. Anything else is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "data/carmen.h"
#include "fuzz/check.h"
#include "geometry/errors.h"

namespace {

bool finite(const echoloc::Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

void check(const echoloc::CarmenLog& log) {
  FUZZ_CHECK(!log.scans.empty());
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    const echoloc::LaserScan& s = log.scans[i];
    FUZZ_CHECK(finite(s.pose) && finite(s.odom) && std::isfinite(s.t));
    FUZZ_CHECK(!s.ranges.empty() && s.max_range > 0.0);
    for (const double r : s.ranges) FUZZ_CHECK(std::isfinite(r));
    if (i > 0) FUZZ_CHECK(s.t >= log.scans[i - 1].t);
  }
  for (std::size_t i = 0; i < log.odometry.size(); ++i) {
    FUZZ_CHECK(finite(log.odometry[i].pose) && std::isfinite(log.odometry[i].t));
    if (i > 0) FUZZ_CHECK(log.odometry[i].t >= log.odometry[i - 1].t);
  }
}

// A file of this process for the gzip path (libFuzzer runs inputs one at a time).
const std::string& scratch_file() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("echoloc-fuzz-carmen-" + std::to_string(::getpid()) + ".gz")).string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace echoloc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  try {
    if (gzip) {
      std::ofstream(scratch_file(), std::ios::binary).write(text.data(), static_cast<std::streamsize>(text.size()));
      check(read_carmen(scratch_file()));
    } else {
      std::istringstream in(text);
      check(parse_carmen(in, "fuzz input"));
    }
  } catch (const InputError& e) {
    fuzz::check_one_line(e.what(), gzip ? scratch_file() + ": " : "fuzz input: ");
  }
  if (gzip) std::remove(scratch_file().c_str());
  return 0;
}
