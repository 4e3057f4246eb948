#include "maps/feature_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/errors.h"
#include "support/bad_inputs.h"

namespace echoloc {
namespace {

const std::string kData = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data";

using testing::input_error;

void expect_message(const std::string& message, const std::string& source, const std::string& where,
                    const std::string& problem) {
  testing::expect_message(message, source, where, problem, {"feature "});
}

void expect_parse_error(const std::string& text, const std::string& where, const std::string& problem,
                        const MapLimits& limits = {}) {
  SCOPED_TRACE(text.substr(0, 200));
  const std::string message = input_error([&] { parse_map(text, "inline.json", limits); });
  expect_message(message, "inline.json", where, problem);
}

std::string with_features(const std::string& features) {
  return R"({"format": "echoloc-map/1", "features": [)" + features + "]}";
}

const std::string kPlane = R"({"type": "plane", "a": [0, 0], "b": [4, 0]})";

void expect_same(const FeatureMap& x, const FeatureMap& y) {
  EXPECT_EQ(x.name, y.name);
  ASSERT_EQ(x.features.size(), y.features.size());
  for (std::size_t i = 0; i < x.features.size(); ++i) {
    SCOPED_TRACE("feature " + std::to_string(i));
    const Target& a = x.features[i].target;
    const Target& b = y.features[i].target;
    EXPECT_EQ(a.type, b.type);
    EXPECT_EQ(a.a, b.a);  // exact: numbers round-trip bit for bit
    EXPECT_EQ(a.b, b.b);
    EXPECT_EQ(a.radius, b.radius);
    EXPECT_EQ(a.free_side, b.free_side);
    EXPECT_EQ(x.features[i].id, y.features[i].id);
  }
}

std::filesystem::path temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("echoloc-maps-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

// ---------------------------------------------------------------------------------------------

TEST(FeatureMap, ReadsTheGoodMap) {
  const FeatureMap map = read_map(kData + "/good-map.json");
  EXPECT_EQ(map.name, "small room");
  ASSERT_EQ(map.features.size(), 8u);
  const auto& f = map.features;
  EXPECT_EQ(f[0].target.type, TargetType::Plane);
  EXPECT_EQ(f[0].target.a, Eigen::Vector2d(0, 0));
  EXPECT_EQ(f[0].target.b, Eigen::Vector2d(4, 0));
  EXPECT_EQ(f[0].target.free_side, FreeSide::Left);
  EXPECT_EQ(f[0].id, FeatureId(std::string("south")));
  EXPECT_EQ(f[1].target.free_side, FreeSide::Both);
  EXPECT_EQ(f[1].id, FeatureId(std::int64_t{1}));
  EXPECT_EQ(f[2].id, FeatureId());
  EXPECT_EQ(f[3].target.free_side, FreeSide::Right);
  EXPECT_EQ(f[4].target.type, TargetType::Corner);
  EXPECT_EQ(f[4].target.a, Eigen::Vector2d(0, 0));
  EXPECT_EQ(f[6].target.type, TargetType::Edge);
  EXPECT_EQ(f[6].target.a, Eigen::Vector2d(2, 3));
  EXPECT_EQ(f[7].target.type, TargetType::Cylinder);
  EXPECT_EQ(f[7].target.a, Eigen::Vector2d(2.5, 1.5));
  EXPECT_EQ(f[7].target.radius, 0.22);
  EXPECT_EQ(f[7].id, FeatureId(std::int64_t{7}));
  for (const Feature& feature : f) EXPECT_TRUE(feature.target.wedge.empty());
}

TEST(FeatureMap, RoundTripsThroughCanonicalJson) {
  const FeatureMap map = read_map(kData + "/good-map.json");
  const std::string text = to_json(map);
  const FeatureMap again = parse_map(text, "canonical");
  expect_same(map, again);
  EXPECT_EQ(to_json(again), text);  // the canonical form is a fixed point
  EXPECT_NE(text.find("\"format\": \"echoloc-map/1\""), std::string::npos);
  EXPECT_EQ(text.find("comment"), std::string::npos);  // unknown keys are not carried over
}

TEST(FeatureMap, RoundTripKeepsFullPrecisionAndIds) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coordinate(-1e5, 1e5);
  std::uniform_real_distribution<double> radius(1e-6, 10.0);
  FeatureMap map;
  map.name = "precision \"quoted\" \n name";
  for (int i = 0; i < 200; ++i) {
    Feature f;
    const Eigen::Vector2d p(coordinate(rng), coordinate(rng));
    switch (i % 4) {
      case 0:
        f.target = Target::plane(p, {coordinate(rng), coordinate(rng)}, static_cast<FreeSide>((i / 4) % 3));
        break;
      case 1:
        f.target = Target::corner(p);
        break;
      case 2:
        f.target = Target::edge(p);
        break;
      case 3:
        f.target = Target::cylinder(p, radius(rng));
        break;
    }
    if (i % 3 == 0) f.id = std::int64_t{i} - 100;
    if (i % 3 == 1) f.id = "id-" + std::to_string(i);
    map.features.push_back(f);
  }
  map.features[0].id = std::numeric_limits<std::int64_t>::max();
  map.features[3].id = std::numeric_limits<std::int64_t>::min();
  map.features[1].target.a = {1e-300, -0.0};
  map.features[5].target.a = {0.1, 1.0 / 3.0};
  expect_same(map, parse_map(to_json(map), "random"));
}

TEST(FeatureMap, WriteThenReadFile) {
  const FeatureMap map = read_map(kData + "/good-map.json");
  const auto path = temp_path("written-map.json").string();
  write_map(map, path);
  expect_same(map, read_map(path));
  std::filesystem::remove(path);
}

TEST(FeatureMap, WriteToAnImpossiblePathThrows) {
  const FeatureMap map = read_map(kData + "/good-map.json");
  EXPECT_THROW(write_map(map, "/nonexistent-dir/x/map.json"), Error);
}

TEST(FeatureMap, AcceptsOptionalAndExtraKeys) {
  const FeatureMap map = parse_map(
      R"({"format": "echoloc-map/1", "future": {"x": [1, 2]}, "features": [
           {"type": "plane", "a": [0, 0], "b": [1e6, -1e6], "colour": "red", "id": -3},
           {"type": "corner", "p": [1, 1], "free_side": "left"},
           {"type": "cylinder", "c": [0, 0], "r": 1e-3, "id": ""}]})",
      "x");
  EXPECT_EQ(map.name, "");
  ASSERT_EQ(map.features.size(), 3u);
  EXPECT_EQ(map.features[0].id, FeatureId(std::int64_t{-3}));
  EXPECT_EQ(map.features[0].target.b, Eigen::Vector2d(1e6, -1e6));  // exactly at the limit
  EXPECT_EQ(map.features[1].target.free_side, FreeSide::Both);      // meaningless for points
  EXPECT_EQ(map.features[2].id, FeatureId(std::string()));
}

TEST(FeatureMap, AcceptsNestingUpToTheLimit) {
  // Top-level object (level 1) + 63 nested arrays = 64 levels: accepted.
  const std::string deep = std::string(63, '[') + std::string(63, ']');
  EXPECT_NO_THROW(parse_map(R"({"format": "echoloc-map/1", "x": )" + deep + ", \"features\": [" + kPlane + "]}", "x"));
  const std::string deeper = std::string(64, '[') + std::string(64, ']');
  expect_parse_error(R"({"format": "echoloc-map/1", "x": )" + deeper + ", \"features\": [" + kPlane + "]}", "",
                     "JSON nested deeper than 64 levels");
}

TEST(FeatureMap, RejectsVeryDeepNestingQuicklyWithoutCrashing) {
  const auto start = std::chrono::steady_clock::now();
  expect_parse_error(std::string(5'000'000, '['), "", "JSON nested deeper than 64 levels");
  expect_parse_error(with_features(std::string(1'000'000, '[')), "feature 0", "nested deeper than 64 levels");
  expect_parse_error(with_features(kPlane + ", " + std::string(1'000'000, '[')), "feature 1",
                     "nested deeper than 64 levels");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

// Each malformed file of tests/data/bad/map-*.json against its README row.
TEST(FeatureMap, RejectsEveryBadFixtureAsDocumented) {
  const std::vector<testing::BadInput> rows = testing::bad_inputs("map-");
  EXPECT_GE(rows.size(), 12u);
  for (const testing::BadInput& f : rows) {
    SCOPED_TRACE(f.file);
    const std::string path = testing::kBadInputs + "/" + f.file;
    expect_message(input_error([&] { read_map(path); }), path, f.where, f.problem);
  }
  testing::expect_table_covers_every_file("map-");
}

TEST(FeatureMap, RejectsMalformedDocuments) {
  expect_parse_error("", "", "not JSON: syntax error at byte 1");
  expect_parse_error("{\"format\": \"echoloc-map/1\",\n \"features\": [\n" + kPlane + ",\n]}", "feature 1",
                     "not JSON: syntax error at byte");
  expect_parse_error("{} trailing", "", "not JSON: syntax error");
  expect_parse_error("{\"format\": \"echoloc-map/1\", /* comment */ \"features\": []}", "", "not JSON");
  expect_parse_error("\"just a string\"", "", "top level must be a JSON object, got string 'just a string'");
  expect_parse_error("null", "", "top level must be a JSON object, got null");
  expect_parse_error(R"({"format": 1, "features": [)" + kPlane + "]}", "", "\"format\" must be a string");
  expect_parse_error(R"({"format": "echoloc-log/1", "features": [)" + kPlane + "]}", "",
                     "format 'echoloc-log/1' is not supported (expected echoloc-map/1)");
  expect_parse_error(R"({"format": "echoloc-map/1", "features": null})", "", "\"features\" must be an array, got null");
  expect_parse_error(R"({"format": "echoloc-map/1", "name": null, "features": [)" + kPlane + "]}", "",
                     "\"name\" must be a string, got null");
}

TEST(FeatureMap, RejectsMalformedFeatures) {
  expect_parse_error(with_features(kPlane + ", 3"), "feature 1", "expected an object, got 3");
  expect_parse_error(with_features(R"({"type": 3})"), "feature 0", "\"type\" must be a string, got 3");
  expect_parse_error(with_features(kPlane + R"(, {"type": "Plane", "a": [0, 0], "b": [1, 0]})"), "feature 1",
                     "unknown type 'Plane'");
  expect_parse_error(with_features(R"({"type": "plane", "b": [1, 0]})"), "feature 0", "\"a\" is missing");
  expect_parse_error(with_features(R"({"type": "plane", "a": 0, "b": [1, 0]})"), "feature 0",
                     "\"a\" must be an array of 2 numbers, got 0");
  expect_parse_error(with_features(R"({"type": "plane", "a": [0], "b": [1, 0]})"), "feature 0",
                     "\"a\" must be an array of 2 numbers, got an array of 1 element");
  expect_parse_error(with_features(R"({"type": "plane", "a": [0, true], "b": [1, 0]})"), "feature 0",
                     "\"a\"[1] must be a finite number, got true");
  expect_parse_error(with_features(R"({"type": "plane", "a": [0, [1]], "b": [1, 0]})"), "feature 0",
                     "\"a\"[1] must be a finite number, got an array");
  expect_parse_error(with_features(R"({"type": "corner", "p": [0, NaN]})"), "feature 0", "not JSON: syntax error");
  expect_parse_error(with_features(R"({"type": "corner", "p": [-1e400, 0]})"), "feature 0",
                     "not JSON: number out of range");
  expect_parse_error(with_features(R"({"type": "edge", "p": [0, -1000000.5]})"), "feature 0",
                     "\"p\"[1] = -1000000.5 exceeds the coordinate limit of 1000000.0");
  expect_parse_error(with_features(R"({"type": "plane", "a": [0.5, 0.5], "b": [0.5, 0.5]})"), "feature 0",
                     "plane has zero length");
  expect_parse_error(with_features(R"({"type": "plane", "a": [0.5, 0.5], "b": [0.5, 0.5000000000005]})"), "feature 0",
                     "plane has zero length");
  expect_parse_error(with_features(R"({"type": "cylinder", "c": [0, 0], "r": "1"})"), "feature 0",
                     "\"r\" must be a finite number, got string '1'");
  expect_parse_error(with_features(R"({"type": "cylinder", "c": [0, 0], "r": null})"), "feature 0",
                     "\"r\" must be a finite number, got null");
  expect_parse_error(with_features(R"({"type": "cylinder", "c": [0, 0], "r": -0.0})"), "feature 0",
                     "cylinder radius \"r\" must be > 0");
  expect_parse_error(with_features(R"({"type": "cylinder", "c": [0, 0], "r": 2e6})"), "feature 0",
                     "exceeds the coordinate limit");
  expect_parse_error(with_features(R"({"type": "plane", "a": [0, 0], "b": [1, 0], "free_side": "LEFT"})"), "feature 0",
                     "\"free_side\" must be \"left\" or \"right\"");
  expect_parse_error(with_features(R"({"type": "plane", "a": [0, 0], "b": [1, 0], "free_side": null})"), "feature 0",
                     "\"free_side\" must be \"left\" or \"right\"");
  expect_parse_error(with_features(R"({"type": "corner", "p": [0, 0], "id": true})"), "feature 0",
                     "\"id\" must be an integer or a string, got true");
  expect_parse_error(with_features(R"({"type": "corner", "p": [0, 0], "id": null})"), "feature 0",
                     "\"id\" must be an integer or a string, got null");
  expect_parse_error(with_features(R"({"type": "corner", "p": [0, 0], "id": 1.0})"), "feature 0",
                     "\"id\" must be an integer or a string, got 1.0");
  expect_parse_error(with_features(R"({"type": "corner", "p": [0, 0], "id": 18446744073709551615})"), "feature 0",
                     "\"id\" 18446744073709551615 is out of range");
}

TEST(FeatureMap, MessagesStayOnOneLine) {
  // Control characters in a quoted value or in the source name are escaped.
  const std::string message =
      input_error([] { parse_map(with_features(R"({"type": "wall\nsecond line"})"), "two\nlines.json"); });
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_NE(message.find("unknown type 'wall\\nsecond line'"), std::string::npos) << message;
  const std::string long_type(10000, 'x');
  const std::string long_message =
      input_error([&] { parse_map(with_features(R"({"type": ")" + long_type + "\"}"), "x"); });
  EXPECT_LT(long_message.size(), 300u);
}

TEST(FeatureMap, RejectsDuplicatePlanesNamingBothIndices) {
  // Same order, reversed order, within the 1e-9 tolerance, across a hashing cell boundary.
  expect_parse_error(with_features(kPlane + ", " + kPlane), "feature 1", "plane duplicates feature 0");
  expect_parse_error(
      with_features(kPlane + R"(, {"type": "corner", "p": [0, 0]}, {"type": "plane", "a": [4, 0], "b": [0, 0]})"),
      "feature 2", "plane duplicates feature 0");
  expect_parse_error(with_features(kPlane + R"(, {"type": "plane", "a": [4.0000000005, 0], "b": [0, -0.0000000005]})"),
                     "feature 1", "plane duplicates feature 0");
  // (the duplicate check hashes endpoints into cells of 1.234567e-6 m)
  expect_parse_error(with_features(R"({"type": "plane", "a": [0.0000012345669999, 0], "b": [1, 0]},
                                      {"type": "plane", "a": [0.0000012345670001, 0], "b": [1, 0]})"),
                     "feature 1", "plane duplicates feature 0");
  expect_parse_error(with_features(R"({"type": "plane", "a": [-0.0000000001, 0], "b": [1, 0]},
                                      {"type": "plane", "a": [0.0000000001, 0], "b": [1, 0.0000000001]})"),
                     "feature 1", "plane duplicates feature 0");
}

TEST(FeatureMap, AcceptsPlanesThatAreNotDuplicates) {
  // Sharing one endpoint, overlapping, or offset by more than the tolerance.
  const FeatureMap map = parse_map(with_features(kPlane + R"(,
      {"type": "plane", "a": [4, 0], "b": [4, 3]},
      {"type": "plane", "a": [0, 0], "b": [2, 0]},
      {"type": "plane", "a": [0, 0], "b": [4, 0.000001]},
      {"type": "plane", "a": [4.00000001, 0], "b": [0, 0]},
      {"type": "corner", "p": [0, 0]}, {"type": "corner", "p": [0, 0]})"),
                                   "x");
  EXPECT_EQ(map.features.size(), 7u);
}

TEST(FeatureMap, DuplicateCheckIsFastOnLargeMaps) {
  // 100000 collinear wall pieces along one line (the worst case for a sort by x).
  std::ostringstream text;
  text << R"({"format": "echoloc-map/1", "features": [)";
  for (int i = 0; i < 100000; ++i) {
    text << (i ? "," : "") << R"({"type": "plane", "a": [0, )" << i * 0.1 << R"(], "b": [0, )" << i * 0.1 + 0.05
         << "]}";
  }
  text << "]}";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(parse_map(text.str(), "big").features.size(), 100000u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

TEST(FeatureMap, EnforcesLimits) {
  MapLimits limits;
  limits.max_features = 2;
  expect_parse_error(with_features(kPlane + R"(, {"type": "corner", "p": [0, 0]}, {"type": "edge", "p": [1, 0]})"), "",
                     "\"features\" has 3 features, more than the limit of 2", limits);
  limits = {};
  limits.max_coordinate = 3.0;
  expect_parse_error(with_features(kPlane), "feature 0", "\"b\"[0] = 4.0 exceeds the coordinate limit of 3.0", limits);
  limits = {};
  limits.max_bytes = 10;
  expect_parse_error(with_features(kPlane), "", "larger than the limit of 10 bytes", limits);
}

TEST(FeatureMap, ChecksTheFileSizeBeforeParsing) {
  MapLimits limits;
  limits.max_bytes = 100;
  const std::string path = kData + "/good-map.json";
  const std::string message = input_error([&] { read_map(path, limits); });
  expect_message(message, path, "", "larger than the limit of 100 bytes");
  EXPECT_NE(message.find("file is " + std::to_string(std::filesystem::file_size(path)) + " bytes"), std::string::npos)
      << message;
}

TEST(FeatureMap, RejectsUnreadableFiles) {
  const std::string missing = kData + "/no-such-map.json";
  expect_message(input_error([&] { read_map(missing); }), missing, "", "cannot open: No such file or directory");
  expect_message(input_error([&] { read_map(kData); }), kData, "", "is a directory");
  expect_message(input_error([] { read_map(""); }), "(empty path)", "", "cannot open");
}

TEST(FeatureMap, MakeSceneKeepsFeatureOrder) {
  const FeatureMap map = read_map(kData + "/good-map.json");
  const Scene scene = make_scene(map);
  ASSERT_EQ(scene.targets().size(), map.features.size());
  for (std::size_t i = 0; i < map.features.size(); ++i) {
    EXPECT_EQ(scene.targets()[i].type, map.features[i].target.type) << i;
    EXPECT_EQ(scene.targets()[i].a, map.features[i].target.a) << i;
  }
}

TEST(FeatureMap, CarriesItsFreeSpaceThroughJsonAndIntoTheScene) {
  FeatureMap map = read_map(kData + "/good-map.json");
  // A 7 x 5 raster of 0.5 m cells, turned by 30 deg: a free row, the rest a checkerboard of
  // free and occupied or unknown cells.
  std::vector<GroundCell> cells(35);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 7; ++i)
      cells[std::size_t(j) * 7 + i] = j == 2 || (i + j) % 2 == 0 ? GroundCell::Free
                                      : i % 3 == 0               ? GroundCell::Occupied
                                                                 : GroundCell::Unknown;
  map.free_space = Ground(Pose2{1.0, -2.0, 0.5236}, 0.5, 7, 5, cells);
  const std::string text = to_json(map);
  const FeatureMap again = parse_map(text, "canonical");
  expect_same(map, again);
  EXPECT_EQ(to_json(again), text);
  ASSERT_FALSE(again.free_space.empty());
  EXPECT_EQ(again.free_space.width(), 7);
  EXPECT_EQ(again.free_space.height(), 5);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 7; ++i) EXPECT_EQ(again.free_space.state(i, j), cells[std::size_t(j) * 7 + i]) << i << "," << j;
  EXPECT_EQ(again.free_space.free_cells(), map.free_space.free_cells());
  // The scene holds the free space grown by the margin: a blocked cell's centre between free
  // cells is held, a point 2 m outside the raster is not; without free space, everything is.
  const Scene scene = make_scene(again, 0.5);
  EXPECT_TRUE(scene.ground().holds(again.free_space.centre(1, 0)));
  EXPECT_FALSE(again.free_space.holds(again.free_space.centre(1, 0)));
  EXPECT_FALSE(scene.ground().holds(again.free_space.centre(3, 2) + Eigen::Vector2d(0.0, 100.0)));
  EXPECT_TRUE(make_scene(read_map(kData + "/good-map.json")).ground().holds(Eigen::Vector2d(1e5, 1e5)));
}

}  // namespace
}  // namespace echoloc
