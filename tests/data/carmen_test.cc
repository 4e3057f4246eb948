#include "data/carmen.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/errors.h"
#include "support/bad_inputs.h"

namespace echoloc {
namespace {

const std::string kSamples = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data/carmen";
// The whole Radish logs the repository ships (data/real/raw/README.md).
const std::string kRadish = std::string(ECHOLOC_SOURCE_DIR) + "/data/real/raw";

using testing::input_error;

CarmenLog parse_text(const std::string& text, const CarmenLimits& limits = {}) {
  std::istringstream in(text);
  return parse_carmen(in, "inline.log", limits);
}

void expect_parse_error(const std::string& text, const std::string& where, const std::string& problem,
                        const CarmenLimits& limits = {}) {
  SCOPED_TRACE(text.substr(0, 300));
  testing::expect_message(input_error([&] { parse_text(text, limits); }), "inline.log", where, problem, {"line "});
}

// A FLASER line of n beams, range r, pose (x, y, th), timestamps ipc / logger.
std::string flaser(int n, double r = 1.5, double x = 1, double y = 2, double th = 0.5, double ts = 10.0) {
  std::ostringstream s;
  s << "FLASER " << n;
  for (int i = 0; i < n; ++i) s << ' ' << r;
  s << ' ' << x << ' ' << y << ' ' << th << ' ' << x << ' ' << y << ' ' << th << ' ' << ts << " host " << ts << '\n';
  return s.str();
}

std::string odom(double x, double ts) {
  std::ostringstream s;
  s << "ODOM " << x << " 0 0 0 0 0 " << ts << " host " << ts << '\n';
  return s.str();
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("carmen_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

void expect_same(const CarmenLog& a, const CarmenLog& b) {
  ASSERT_EQ(a.scans.size(), b.scans.size());
  ASSERT_EQ(a.odometry.size(), b.odometry.size());
  EXPECT_EQ(a.skipped_lines, b.skipped_lines);
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    EXPECT_EQ(a.scans[i].t, b.scans[i].t);
    EXPECT_EQ(a.scans[i].pose.x, b.scans[i].pose.x);
    EXPECT_EQ(a.scans[i].pose.y, b.scans[i].pose.y);
    EXPECT_EQ(a.scans[i].pose.theta, b.scans[i].pose.theta);
    EXPECT_EQ(a.scans[i].ranges, b.scans[i].ranges);
  }
  for (std::size_t i = 0; i < a.odometry.size(); ++i) {
    EXPECT_EQ(a.odometry[i].t, b.odometry[i].t);
    EXPECT_EQ(a.odometry[i].pose.x, b.odometry[i].pose.x);
  }
}

TEST(Carmen, InfiniteCorridorSample) {
  const CarmenLog log = read_carmen(kSamples + "/infinite-corridor-sample.log");
  ASSERT_EQ(log.scans.size(), 12u);
  EXPECT_EQ(log.odometry.size(), 118u);
  EXPECT_EQ(log.skipped_lines, 11u);  // NEFF
  const LaserScan& s = log.scans.front();
  ASSERT_EQ(s.ranges.size(), 180u);
  EXPECT_EQ(s.ranges[0], 1.33);
  EXPECT_EQ(s.ranges[1], 1.38);
  EXPECT_EQ(s.ranges[9], 1.27);
  EXPECT_EQ(s.ranges[179], 1.23);
  EXPECT_EQ(s.pose.x, 1.00824);
  EXPECT_EQ(s.pose.y, -0.0167813);
  EXPECT_EQ(s.pose.theta, 0.00595701);
  EXPECT_EQ(s.odom.x, 1.00824);
  EXPECT_DOUBLE_EQ(s.start_angle, -std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(s.angular_resolution, std::numbers::pi / 180);
  EXPECT_EQ(s.max_range, 80.0);
  // Timestamps here run backwards from 0 and then wrap to 4.29497e+09: t stays at the first.
  for (const LaserScan& scan : log.scans) EXPECT_EQ(scan.t, -0.445999);
  EXPECT_EQ(log.odometry.front().t, 0.0);
}

TEST(Carmen, IntelSample) {
  const CarmenLog log = read_carmen(kSamples + "/intel-sample.log");
  ASSERT_EQ(log.scans.size(), 12u);
  EXPECT_EQ(log.odometry.size(), 282u);
  EXPECT_EQ(log.skipped_lines, 15u);  // 2 comments, 2 PARAM, 11 NEFF
  const LaserScan& s = log.scans.front();
  ASSERT_EQ(s.ranges.size(), 180u);
  EXPECT_EQ(s.ranges[0], 1.09);
  EXPECT_EQ(s.ranges[1], 1.08);
  EXPECT_EQ(s.ranges[179], 1.23);
  EXPECT_EQ(s.pose.x, 0.600266);
  EXPECT_EQ(s.pose.y, -0.0320327);
  EXPECT_EQ(s.pose.theta, -0.354665);
  EXPECT_EQ(s.t, 32.9068);
  EXPECT_EQ(log.odometry.front().t, 0.000246);
  for (std::size_t i = 1; i < log.scans.size(); ++i) EXPECT_GE(log.scans[i].t, log.scans[i - 1].t);
}

TEST(Carmen, CsailSample361BeamsAndParamMaxRange) {
  const CarmenLog log = read_carmen(kSamples + "/csail-sample.log");
  ASSERT_EQ(log.scans.size(), 12u);
  EXPECT_EQ(log.odometry.size(), 127u);
  EXPECT_EQ(log.skipped_lines, 132u);  // 2 comments, 119 PARAM, 11 NEFF
  const LaserScan& s = log.scans.front();
  ASSERT_EQ(s.ranges.size(), 361u);
  EXPECT_EQ(s.ranges[0], 81.91);
  EXPECT_EQ(s.ranges[360], 2.12);
  EXPECT_EQ(s.pose.x, 0.154);
  EXPECT_EQ(s.pose.y, 0.068);
  EXPECT_EQ(s.pose.theta, 0.562729);
  EXPECT_EQ(s.max_range, 50.0);  // PARAM robot_front_laser_max 50
  EXPECT_DOUBLE_EQ(s.angular_resolution, 0.5 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(s.start_angle + 360 * s.angular_resolution, std::numbers::pi / 2);
  EXPECT_EQ(s.t, 1.13486e+09);
}

TEST(Carmen, GzipAndPlainGiveIdenticalResults) {
  const CarmenLog plain = read_carmen(kSamples + "/intel-sample.log");
  const CarmenLog gz = read_carmen(kSamples + "/intel-sample.log.gz");
  expect_same(plain, gz);
  // Detection is by content, not by name: a gzip file without .gz and a plain one with .gz.
  const std::string renamed_gz = temp_path("compressed.log");
  const std::string renamed_plain = temp_path("plain.log.gz");
  std::filesystem::copy_file(kSamples + "/intel-sample.log.gz", renamed_gz,
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(kSamples + "/intel-sample.log", renamed_plain,
                             std::filesystem::copy_options::overwrite_existing);
  expect_same(plain, read_carmen(renamed_gz));
  expect_same(plain, read_carmen(renamed_plain));
  std::filesystem::remove(renamed_gz);
  std::filesystem::remove(renamed_plain);
}

TEST(Carmen, ParseFromStreamMatchesFile) {
  std::ifstream in(kSamples + "/intel-sample.log");
  expect_same(parse_carmen(in, "intel"), read_carmen(kSamples + "/intel-sample.log"));
}

TEST(Carmen, CommentsParamsAndUnknownMessagesAreSkipped) {
  const std::string text =
      "# a comment\n"
      "PARAM robot_front_laser_max 30 0 host 0\n"
      "SYNC 1 2 host 3\n"
      "NMEA $GPGGA,1,2 host 3\n"
      "RAWLASER1 0 -1.57 3.14 0.0175 80 0.01 0 2 1 1 0 1 host 1\n"
      "WHATEVER 1 2 3\n"
      "\n" +
      odom(0.5, 1.0) + flaser(4, 2.0) + "RLASER 1 2 3\n";
  const CarmenLog log = parse_text(text);
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.odometry.size(), 1u);
  EXPECT_EQ(log.skipped_lines, 7u);  // blank line not counted
  EXPECT_EQ(log.scans[0].max_range, 30.0);
  EXPECT_DOUBLE_EQ(log.scans[0].angular_resolution, std::numbers::pi / 4);
  EXPECT_EQ(log.scans[0].ranges, std::vector<double>(4, 2.0));
}

TEST(Carmen, RobotLaserUsesLaserPoseAndItsOwnGeometry) {
  // type start fov res max acc rem n r1 r2 r3 k rem1 laser(3) robot(3) tv rv fsd ssd axis ipc host logger
  const std::string text =
      "ROBOTLASER1 0 -1 2 1 20 0.01 0 3 1.5 2.5 3.5 1 0.7 1.2 2.3 0.4 1.0 2.0 0.4 0.1 0.2 0.3 0.4 0.5 "
      "5 host 6\r\n";
  const CarmenLog log = parse_text(text);
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserScan& s = log.scans[0];
  EXPECT_EQ(s.ranges, (std::vector<double>{1.5, 2.5, 3.5}));
  EXPECT_EQ(s.start_angle, -1.0);
  EXPECT_EQ(s.angular_resolution, 1.0);
  EXPECT_EQ(s.max_range, 20.0);
  EXPECT_EQ(s.pose.x, 1.2);
  EXPECT_EQ(s.pose.y, 2.3);
  EXPECT_EQ(s.odom.x, 1.0);
  EXPECT_EQ(s.t, 6.0);
  expect_parse_error("ROBOTLASER1 0 -1 2 1 20 0.01 0 3 1.5 2.5 3.5 1 0.7 1.2 2.3 0.4 5 host 6\n", "line 1",
                     "ROBOTLASER1: expected 28 fields for 3 ranges and 1 remissions, found 20");
}

TEST(Carmen, TimeIsNonDecreasingAndBrokenStampsFallBack) {
  const std::string text = odom(0, 5.0) + flaser(3, 1, 0, 0, 0, 7.0) + odom(1, 4.29497e+09) + odom(2, 6.0) +
                           "ODOM 3 0 0 0 0 0 9 host nan\n" + flaser(3, 1, 0, 0, 0, 6.5) + flaser(3, 1, 0, 0, 0, 8.0);
  const CarmenLog log = parse_text(text);
  ASSERT_EQ(log.odometry.size(), 4u);
  EXPECT_EQ(log.odometry[0].t, 5.0);
  EXPECT_EQ(log.scans[0].t, 7.0);
  EXPECT_EQ(log.odometry[1].t, 5.0);  // broken: previous odometry t
  EXPECT_EQ(log.odometry[2].t, 6.0);  // streams are clamped separately: the scan's 7 is ignored
  EXPECT_EQ(log.odometry[3].t, 9.0);  // logger NaN: ipc timestamp
  ASSERT_EQ(log.scans.size(), 3u);
  EXPECT_EQ(log.scans[1].t, 7.0);  // backwards: clamped
  EXPECT_EQ(log.scans[2].t, 8.0);
}

TEST(Carmen, MalformedLinesGiveOneLineErrorsWithTheLineNumber) {
  const std::string head = "# header\n" + odom(0, 1);  // two good lines first
  // Truncated FLASER (only 12 ranges of 180, no pose).
  expect_parse_error(head + "FLASER 180 1 1 1 1 1 1 1 1 1 1 1 1\n", "line 3", "FLASER: expected 180 ranges");
  // Wrong count: 181 values where 180 are announced.
  std::string wrong = flaser(180);
  wrong.replace(wrong.find(' ', 11), 0, " 1.5");
  expect_parse_error(head + wrong, "line 3", "FLASER: expected 180 ranges, found 181");
  expect_parse_error(head + flaser(181).replace(7, 3, "180"), "line 3", "expected 180 ranges, found 181");
  // Not a number.
  std::string abc = flaser(180);
  abc.replace(abc.find("1.5"), 3, "abc");
  expect_parse_error(head + abc, "line 3", "FLASER: not a number 'abc' in field 3");
  expect_parse_error(head + "ODOM 1 2 x 0 0 0 1 host 1\n", "line 3", "ODOM: not a number 'x' in field 4");
  expect_parse_error(head + "FLASER many 1 2\n", "line 3", "bad number of ranges 'many'");
  // NaN and infinity.
  std::string nan = flaser(180);
  nan.replace(nan.find("1.5"), 3, "nan");
  expect_parse_error(head + nan, "line 3", "FLASER: non-finite value 'nan' in field 3");
  expect_parse_error(head + flaser(2, 1, 0, 0, 0, 1) + "ODOM 1 inf 0 0 0 0 1 host 1\n", "line 4",
                     "ODOM: non-finite value 'inf' in field 3");
  // ODOM with a missing field.
  expect_parse_error(head + "ODOM 1 2 3 0 0 1 host 1\n", "line 3", "ODOM: expected 9 fields");
}

TEST(Carmen, NoScansAndLimits) {
  expect_parse_error("", "", "no laser scans");
  expect_parse_error("# only\n" + odom(1, 1), "", "no laser scans");
  CarmenLimits lines;
  lines.max_lines = 3;
  expect_parse_error(odom(0, 0) + odom(0, 0) + odom(0, 0) + odom(0, 0) + flaser(2), "", "max_lines", lines);
  CarmenLimits bytes;
  bytes.max_bytes = 100;
  expect_parse_error(flaser(180), "", "max_bytes", bytes);
  testing::expect_message(input_error([&] { read_carmen(kSamples + "/intel-sample.log.gz", bytes); }),
                          kSamples + "/intel-sample.log.gz", "", "max_bytes");
  const std::string missing = kSamples + "/no-such.log";
  testing::expect_message(input_error([&] { read_carmen(missing); }), missing, "", "cannot open");
}

TEST(Carmen, TruncatedGzipIsAnInputError) {
  std::ifstream in(kSamples + "/intel-sample.log.gz", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = temp_path("truncated.gz");
  {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  testing::expect_message(input_error([&] { read_carmen(path); }), path, "",
                          "corrupt gzip data (unexpected end of file)");
  std::filesystem::remove(path);
}

TEST(Carmen, WholeInfiniteCorridorLog) {
  const std::string path = kRadish + "/infinite-corridor-corrected.log.gz";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const auto start = std::chrono::steady_clock::now();
  const CarmenLog log = read_carmen(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[          ] infinite corridor: " << log.scans.size() << " scans, " << log.odometry.size()
            << " odometry, " << log.skipped_lines << " skipped in " << seconds << " s\n";
  EXPECT_GT(log.scans.size(), 1000u);
  EXPECT_EQ(log.scans.size(), 1941u);
  EXPECT_EQ(log.odometry.size(), 18191u);
  EXPECT_LT(seconds, 10.0);
  for (const LaserScan& s : log.scans) {
    ASSERT_EQ(s.ranges.size(), 180u);
    ASSERT_TRUE(s.pose.finite());
  }
}

TEST(Carmen, WholeIntelAndCsailLogs) {
  for (const char* name : {"intel-corrected.log.gz", "csail-corrected.log.gz"}) {
    const std::string path = kRadish + "/" + name;
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const CarmenLog log = read_carmen(path);
    std::cout << "[          ] " << name << ": " << log.scans.size() << " scans, " << log.odometry.size()
              << " odometry\n";
    EXPECT_GT(log.scans.size(), 400u);
  }
}

}  // namespace
}  // namespace echoloc
