#include "data/carmen.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <string_view>

#include <zlib.h>

#include "geometry/errors.h"

namespace echoloc {
namespace {

constexpr double kDefaultFlaserMaxRange = 80.0;
constexpr double kSaneTimestamp = 4.0e9;    // 2^32 ~ 4.295e9: wrapped negative times are above
constexpr std::size_t kMaxBeams = 1000000;  // more beams than this in one scan is absurd
constexpr std::size_t kChunk = 1u << 16;

std::string mib(std::size_t bytes) {
  if (bytes % (1u << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

std::string shorten(std::string_view s) {
  std::string out(s.substr(0, 40));
  if (s.size() > 40) out += "...";
  return out;
}

// One line split into tokens, with the location for messages.
class Line {
 public:
  Line(std::string_view text, const std::string& source, std::size_t number) : source_(source), number_(number) {
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && is_space(text[i])) ++i;
      const std::size_t start = i;
      while (i < text.size() && !is_space(text[i])) ++i;
      if (i > start) tokens_.push_back(text.substr(start, i - start));
    }
  }

  bool empty() const { return tokens_.empty(); }
  std::size_t size() const { return tokens_.size(); }
  std::string_view token(std::size_t i) const { return tokens_[i]; }

  [[noreturn]] void fail(const std::string& problem) const {
    std::string where = source_ + ": line " + std::to_string(number_) + ": ";
    if (!tokens_.empty()) where += std::string(tokens_[0]) + ": ";
    throw InputError(where + problem);
  }

  // Token i (0-based; reported 1-based as "field i+1") as a number; finite unless allowed.
  double number(std::size_t i, bool allow_non_finite = false) const {
    const std::string_view s = tokens_[i];
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range) {
      if (allow_non_finite) return HUGE_VAL;
      fail("number out of range '" + shorten(s) + "' in field " + std::to_string(i + 1));
    }
    if (ec != std::errc() || end != s.data() + s.size()) {
      fail("not a number '" + shorten(s) + "' in field " + std::to_string(i + 1));
    }
    if (!allow_non_finite && !std::isfinite(v)) {
      fail("non-finite value '" + shorten(s) + "' in field " + std::to_string(i + 1));
    }
    return v;
  }

  std::size_t count(std::size_t i, const char* what) const {
    const std::string_view s = tokens_[i];
    std::size_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size()) {
      fail(std::string("bad ") + what + " '" + shorten(s) + "' in field " + std::to_string(i + 1));
    }
    if (v == 0 || v > kMaxBeams) {
      fail(std::string(what) + " " + std::to_string(v) + " in field " + std::to_string(i + 1) + " is out of range 1.." +
           std::to_string(kMaxBeams));
    }
    return v;
  }

  Pose2 pose(std::size_t i) const { return {number(i), number(i + 1), number(i + 2)}; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

  const std::string& source_;
  std::size_t number_;
  std::vector<std::string_view> tokens_;
};

bool sane(double t) { return std::isfinite(t) && std::abs(t) < kSaneTimestamp; }

double guess_flaser_increment(std::size_t n) {
  constexpr double deg = std::numbers::pi / 180.0;
  if (n == 180 || n == 181) return deg;
  if (n == 360 || n == 361) return 0.5 * deg;
  return std::numbers::pi / static_cast<double>(n);
}

class Parser {
 public:
  Parser(const std::string& source, const CarmenLimits& limits) : source_(source), limits_(limits) {}

  void line(std::string_view text) {
    ++line_number_;
    if (line_number_ > limits_.max_lines) {
      throw InputError(source_ + ": more than " + std::to_string(limits_.max_lines) + " lines (max_lines)");
    }
    const Line line(text, source_, line_number_);
    if (line.empty()) return;
    const std::string_view type = line.token(0);
    if (type.front() == '#') {
      ++log_.skipped_lines;
    } else if (type == "FLASER") {
      flaser(line);
    } else if (type.starts_with("ROBOTLASER") && type.size() == 11 && type[10] >= '0' && type[10] <= '9') {
      robotlaser(line);
    } else if (type == "ODOM") {
      odom(line);
    } else {
      if (type == "PARAM") param(line);
      ++log_.skipped_lines;
    }
  }

  CarmenLog finish() {
    if (log_.scans.empty()) throw InputError(source_ + ": no laser scans");
    return std::move(log_);
  }

 private:
  struct Clock {
    double last = 0.0;
    bool started = false;
  };

  // Fields ipc_ts hostname logger_ts at tokens i, i+1, i+2, on the clock of one stream.
  static double timestamp(const Line& line, std::size_t i, Clock& clock) {
    const double ipc = line.number(i, true);
    const double logger = line.number(i + 2, true);
    double t = sane(logger) ? logger : sane(ipc) ? ipc : clock.last;
    if (clock.started) t = std::max(t, clock.last);
    clock.last = t;
    clock.started = true;
    return t;
  }

  void param(const Line& line) {
    if (line.size() >= 3 && line.token(1) == "robot_front_laser_max") {
      const double v = line.number(2);
      if (!(v > 0.0)) line.fail("robot_front_laser_max must be positive, got " + std::string(line.token(2)));
      flaser_max_range_ = v;
    }
  }

  void flaser(const Line& line) {
    if (line.size() < 2) line.fail("missing the number of ranges");
    const std::size_t n = line.count(1, "number of ranges");
    // FLASER n r1..rn + 6 pose values + ipc_ts host logger_ts
    constexpr std::size_t kTail = 9;
    if (line.size() != 2 + n + kTail) {
      const std::size_t found = line.size() >= 2 + kTail ? line.size() - 2 - kTail : 0;
      line.fail("expected " + std::to_string(n) + " ranges, found " + std::to_string(found) + " (the line has " +
                std::to_string(line.size()) + " fields, expected " + std::to_string(2 + n + kTail) + ")");
    }
    LaserScan scan;
    scan.ranges.reserve(n);
    for (std::size_t i = 0; i < n; ++i) scan.ranges.push_back(line.number(2 + i));
    scan.pose = line.pose(2 + n);
    scan.odom = line.pose(5 + n);
    scan.t = timestamp(line, 8 + n, scan_clock_);
    scan.start_angle = -std::numbers::pi / 2.0;
    scan.angular_resolution = guess_flaser_increment(n);
    scan.max_range = flaser_max_range_;
    log_.scans.push_back(std::move(scan));
  }

  void robotlaser(const Line& line) {
    // type start fov res max accuracy remission_mode n r.. k rem.. 3 laser 3 robot 5 ipc host logger
    if (line.size() < 9) line.fail("truncated: " + std::to_string(line.size()) + " fields");
    const std::size_t n = line.count(8, "number of ranges");
    if (line.size() < 10 + n) {
      line.fail("expected " + std::to_string(n) + " ranges, found " + std::to_string(line.size() - 9));
    }
    std::size_t k = 0;
    {
      const std::string_view s = line.token(9 + n);
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), k);
      if (ec != std::errc() || end != s.data() + s.size() || k > kMaxBeams) {
        line.fail("bad number of remissions '" + shorten(s) + "' in field " + std::to_string(10 + n));
      }
    }
    constexpr std::size_t kTail = 3 + 3 + 5 + 3;
    const std::size_t expected = 10 + n + k + kTail;
    if (line.size() != expected) {
      line.fail("expected " + std::to_string(expected) + " fields for " + std::to_string(n) + " ranges and " +
                std::to_string(k) + " remissions, found " + std::to_string(line.size()));
    }
    LaserScan scan;
    scan.start_angle = line.number(2);
    scan.angular_resolution = line.number(4);
    scan.max_range = line.number(5);
    if (!(scan.max_range > 0.0)) line.fail("maximum_range must be positive, got " + std::string(line.token(5)));
    scan.ranges.reserve(n);
    for (std::size_t i = 0; i < n; ++i) scan.ranges.push_back(line.number(9 + i));
    for (std::size_t i = 0; i < k; ++i) line.number(10 + n + i);  // validated, not kept
    const std::size_t p = 10 + n + k;
    scan.pose = line.pose(p);
    scan.odom = line.pose(p + 3);
    for (std::size_t i = 0; i < 5; ++i) line.number(p + 6 + i);
    scan.t = timestamp(line, p + 11, scan_clock_);
    log_.scans.push_back(std::move(scan));
  }

  void odom(const Line& line) {
    if (line.size() != 10) line.fail("expected 9 fields after ODOM, found " + std::to_string(line.size() - 1));
    OdomReading r;
    r.pose = line.pose(1);
    for (std::size_t i = 4; i < 7; ++i) line.number(i);  // tv rv accel: validated, not kept
    r.t = timestamp(line, 7, odom_clock_);
    log_.odometry.push_back(r);
  }

  const std::string& source_;
  const CarmenLimits& limits_;
  CarmenLog log_;
  std::size_t line_number_ = 0;
  Clock scan_clock_, odom_clock_;
  double flaser_max_range_ = kDefaultFlaserMaxRange;
};

// Feeds the lines of the text produced by `read` (which fills up to n bytes and returns how many,
// 0 at the end) to a parser, never holding more than one line plus a chunk.
CarmenLog parse_chunks(const std::function<std::size_t(char*, std::size_t)>& read, const std::string& source,
                       const CarmenLimits& limits) {
  Parser parser(source, limits);
  std::string pending;
  std::vector<char> buffer(kChunk);
  std::size_t total = 0;
  for (;;) {
    const std::size_t got = read(buffer.data(), buffer.size());
    if (got == 0) break;
    total += got;
    if (total > limits.max_bytes) {
      throw InputError(source + ": larger than " + mib(limits.max_bytes) + " of text (max_bytes)");
    }
    std::string_view chunk(buffer.data(), got);
    std::size_t nl;
    while ((nl = chunk.find('\n')) != std::string_view::npos) {
      if (pending.empty()) {
        parser.line(chunk.substr(0, nl));
      } else {
        pending.append(chunk.substr(0, nl));
        parser.line(pending);
        pending.clear();
      }
      chunk.remove_prefix(nl + 1);
    }
    pending.append(chunk);
  }
  if (!pending.empty()) parser.line(pending);
  return parser.finish();
}

}  // namespace

CarmenLog parse_carmen(std::istream& in, const std::string& source, const CarmenLimits& limits) {
  return parse_chunks(
      [&](char* data, std::size_t n) -> std::size_t {
        if (!in) return 0;
        in.read(data, static_cast<std::streamsize>(n));
        if (in.bad()) throw InputError(source + ": read error");
        return static_cast<std::size_t>(in.gcount());
      },
      source, limits);
}

CarmenLog read_carmen(const std::string& path, const CarmenLimits& limits) {
  unsigned char magic[2] = {0, 0};
  std::size_t magic_size = 0;
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path + ": cannot open file");
    probe.read(reinterpret_cast<char*>(magic), 2);
    magic_size = static_cast<std::size_t>(probe.gcount());
  }
  const bool gzip = magic_size == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  if (!gzip) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open file");
    return parse_carmen(in, path, limits);
  }

  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) throw InputError(path + ": cannot open file");
  struct Closer {
    gzFile f;
    ~Closer() { gzclose(f); }
  } closer{file};
  gzbuffer(file, 1u << 17);
  return parse_chunks(
      [&](char* data, std::size_t n) -> std::size_t {
        const int got = gzread(file, data, static_cast<unsigned>(n));
        if (got <= 0) {
          int code = 0;
          const char* what = gzerror(file, &code);
          if (got < 0 || code != Z_OK) {
            std::string detail = what ? what : "unknown error";
            if (detail.starts_with(path + ": ")) detail.erase(0, path.size() + 2);  // zlib prefixes the path
            throw InputError(path + ": corrupt gzip data (" + detail + ")");
          }
        }
        return static_cast<std::size_t>(got);
      },
      path, limits);
}

}  // namespace echoloc
