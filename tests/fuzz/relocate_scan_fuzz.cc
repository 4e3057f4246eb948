// libFuzzer target: the relocator (relocation/relocate.h) fed fuzzed scans against a fixed
// shipped map (maps/environments/museum.json), with a deadline. The bytes decode into a log:
//   byte 0: frames - 1 (mod 3), so 1 to 3 frames carried together by odometry
//   byte 1: the ring, even: a B21 (24 sonars at 0.26 m), odd: 48 sonars on a 0.3 m ring
//   per frame: 3 signed bytes, the odometry step (dx, dy in 5 cm units, dtheta in pi/128), then
//     one little-endian 16-bit word per sensor: below 0xF000 a range of word * 12 m / 0xF000
//     (0 to 12 m, beyond max_range too), else no echo
// Missing bytes read as zero. Whatever the scan, relocate() returns, solutions are finite and
// well-formed (each explains at least N returns with one target per match, best first), and an
// incomplete result means the deadline really passed. Anything else is a finding.
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "data/observations.h"
#include "data/rings.h"
#include "fuzz/check.h"
#include "maps/feature_map.h"
#include "relocation/relocate.h"

namespace {

using namespace echoloc;

constexpr double kDeadlineMs = 100.0;  // short: more inputs per second, and many cut short

const Relocator& relocator() {
  static const Relocator r = [] {
    RelocationConfig config;
    config.min_range = 0.15;
    config.max_range = 10.0;
    config.deadline_ms = kDeadlineMs;
    return Relocator(make_scene(read_map(ECHOLOC_SOURCE_DIR "/maps/environments/museum.json")), config);
  }();
  return r;
}

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  std::int8_t signed_byte() { return static_cast<std::int8_t>(byte()); }
  std::uint16_t word() { return static_cast<std::uint16_t>(byte() | (byte() << 8)); }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

SonarLog decode(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  SonarLog log;
  const int frames = 1 + in.byte() % 3;
  log.sensors = in.byte() % 2 == 0 ? ring_b21() : uniform_ring(48, 0.3);
  log.min_range = 0.15;
  log.max_range = 12.0;
  Pose2 odom;
  for (int k = 0; k < frames; ++k) {
    const double dx = 0.05 * in.signed_byte(), dy = 0.05 * in.signed_byte();
    const double dtheta = std::numbers::pi / 128.0 * in.signed_byte();
    odom = odom.compose(Pose2{dx, dy, dtheta});
    Frame frame;
    frame.t = k;
    frame.odom = odom;
    for (std::size_t i = 0; i < log.sensors.size(); ++i) {
      const std::uint16_t w = in.word();
      if (w < 0xF000)
        frame.ranges.emplace_back(w * 12.0 / 0xF000);
      else
        frame.ranges.emplace_back(std::nullopt);
    }
    log.frames.push_back(std::move(frame));
  }
  return log;
}

bool finite(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Relocator& r = relocator();
  const SonarLog log = decode(data, size);
  const std::vector<Observation> obs = observations(log, 0, static_cast<int>(log.frames.size()) - 1);
  const auto started = std::chrono::steady_clock::now();
  const RelocationResult result = r.relocate(obs);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();

  FUZZ_CHECK(result.complete || ms >= kDeadlineMs);
  const int targets = static_cast<int>(r.scene().targets().size());
  for (std::size_t k = 0; k < result.solutions.size(); ++k) {
    const Solution& s = result.solutions[k];
    FUZZ_CHECK(finite(s.pose) && std::isfinite(s.rms) && s.rms >= 0.0);
    FUZZ_CHECK(s.matches >= r.config().min_matches);
    FUZZ_CHECK(s.matches == static_cast<int>(s.assignment.size()));
    if (k > 0) FUZZ_CHECK(s.matches <= result.solutions[k - 1].matches);
    std::vector<bool> used(obs.size(), false);
    for (const Match& m : s.assignment) {
      FUZZ_CHECK(m.observation >= 0 && m.observation < static_cast<int>(obs.size()));
      FUZZ_CHECK(m.target >= 0 && m.target < targets);
      FUZZ_CHECK(!used[static_cast<std::size_t>(m.observation)]);  // a return matches one target
      used[static_cast<std::size_t>(m.observation)] = true;
    }
  }
  return 0;
}
