// The SVG pictures of report/render.h, parsed back with pugixml: well-formed XML holding the
// expected elements for a known scene (tests/data/good-map.json: 4 walls, 2 corners, an edge, a
// cylinder), returns as arcs at their range, matched returns linked to their feature, robot
// marks with their ranks, the truth, a local map placed at its pose, readable marks on a 250 m
// map; and `echoloc render` end to end.
#include "report/render.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include "data/observations.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"
#include "pipeline/result_json.h"
#include "support/in_process.h"
#include "support/scenes.h"

namespace echoloc {
namespace {

const std::string kData = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data";

struct Parsed {
  pugi::xml_document doc;
  int count(const std::string& xpath) const { return static_cast<int>(doc.select_nodes(xpath.c_str()).size()); }
  pugi::xml_node node(const std::string& xpath) const { return doc.select_node(xpath.c_str()).node(); }
};

void parse(const std::string& svg, Parsed& p) {
  const pugi::xml_parse_result ok = p.doc.load_string(svg.c_str());
  ASSERT_TRUE(ok) << ok.description() << " at offset " << ok.offset;
  ASSERT_STREQ(p.doc.document_element().name(), "svg");
}

// Elements with class `cls` among their classes, under a group of class `group`.
std::string in_group(const std::string& group, const std::string& element, const std::string& cls) {
  return "//g[@class='" + group + "']//" + element + "[contains(concat(' ', @class, ' '), ' " + cls + " ')]";
}

double attr(pugi::xml_node n, const char* name) { return n.attribute(name).as_double(); }

// The known scene: the good map and log, frame 0 (two returns, truth at (0.5, 0.5, 0)); two
// solutions, the first at the truth matching both returns (east wall, north wall).
struct KnownScene {
  FeatureMap map = read_map(kData + "/good-map.json");
  SonarLog log = read_log(kData + "/good-log.json");
  std::vector<Observation> obs = observations(log, 0, 0);
  RelocationResult result;
  RenderInput in;
  KnownScene() {
    result.solutions.push_back({*log.frames[0].truth, 2, 0.01, 1, {{0, 1, 0.0}, {1, 2, 0.0}}, {}});
    result.solutions.push_back({{3.0, 2.0, std::numbers::pi}, 2, 0.02, 1, {}, {}});
    in.map = &map;
    in.observations = obs;
    in.result = &result;
    in.truth = log.frames[0].truth;
  }
};

TEST(Render, KnownSceneHasEveryElement) {
  KnownScene s;
  Parsed p;
  parse(render_svg_document(s.in), p);
  EXPECT_EQ(p.count(in_group("map", "line", "plane")), 4);
  EXPECT_EQ(p.count(in_group("map", "rect", "corner")), 2);
  EXPECT_EQ(p.count(in_group("map", "path", "edge")), 1);
  EXPECT_EQ(p.count(in_group("map", "circle", "cylinder")), 1);
  EXPECT_EQ(p.count(in_group("returns", "path", "return")), 2);
  EXPECT_EQ(p.count(in_group("returns", "path", "matched")), 2);
  EXPECT_EQ(p.count(in_group("returns", "line", "link")), 2);
  EXPECT_EQ(p.count(in_group("solutions", "g", "solution")), 2);
  EXPECT_EQ(p.count("//g[@class='truth']"), 1);
  EXPECT_EQ(p.count("//g[@class='legend']"), 1);
  EXPECT_EQ(p.count("//g[@class='scale']"), 1);
  EXPECT_EQ(p.count("//g[@class='local']"), 0);
  // Rank labels, best drawn last (on top).
  const pugi::xpath_node_set labels = p.doc.select_nodes("//g[@class='solution']/text");
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_STREQ(labels[0].node().child_value(), "2");
  EXPECT_STREQ(labels[1].node().child_value(), "1");
}

TEST(Render, ArcsLieAtTheirRangeAndLinksEndOnTheFeature) {
  KnownScene s;
  Parsed p;
  parse(render_svg_document(s.in), p);
  // Scale from the south wall, (0, 0)-(4, 0).
  const pugi::xml_node south = p.node(in_group("map", "line", "plane"));
  const double scale = std::hypot(attr(south, "x2") - attr(south, "x1"), attr(south, "y2") - attr(south, "y1")) / 4.0;
  ASSERT_GT(scale, 10.0);
  const auto x_of = [&](double x) { return attr(south, "x1") + x * scale; };
  const auto y_of = [&](double y) { return attr(south, "y1") - y * scale; };  // y up on the map

  // Return 0: sensor 0 at (0.7, 0.5) looking +x, 3.8 m. Its arc spans beta = 50 deg at 3.8 m.
  const pugi::xpath_node_set arcs = p.doc.select_nodes(in_group("returns", "path", "return").c_str());
  ASSERT_EQ(arcs.size(), 2u);
  std::istringstream d(arcs[0].node().attribute("d").value());
  char m, a;
  double x0, y0, rx, ry, rot, large, sweep, x1, y1;
  d >> m >> x0 >> y0 >> a >> rx >> ry >> rot >> large >> sweep >> x1 >> y1;
  ASSERT_TRUE(d) << arcs[0].node().attribute("d").value();
  EXPECT_NEAR(rx, 3.8 * scale, 0.05);
  const double half = 25.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(x0, x_of(0.7 + 3.8 * std::cos(half)), 0.05);
  EXPECT_NEAR(y0, y_of(0.5 - 3.8 * std::sin(half)), 0.05);
  EXPECT_NEAR(x1, x_of(0.7 + 3.8 * std::cos(half)), 0.05);
  EXPECT_NEAR(y1, y_of(0.5 + 3.8 * std::sin(half)), 0.05);

  // Its link runs from the sensor to the perpendicular foot on the east wall, (4, 0.5).
  const pugi::xml_node link = p.node(in_group("returns", "line", "link"));
  EXPECT_NEAR(attr(link, "x1"), x_of(0.7), 0.05);
  EXPECT_NEAR(attr(link, "y1"), y_of(0.5), 0.05);
  EXPECT_NEAR(attr(link, "x2"), x_of(4.0), 0.05);
  EXPECT_NEAR(attr(link, "y2"), y_of(0.5), 0.05);
}

TEST(Render, ReturnsHangFromTheChosenSolutionOrTheTruth) {
  KnownScene s;
  RenderConfig c;
  EXPECT_EQ(returns_pose(s.in, c)->x, s.result.solutions[0].pose.x);
  c.returns_at = 2;
  EXPECT_EQ(returns_pose(s.in, c)->x, 3.0);
  Parsed p;
  parse(render_svg_document(s.in, c), p);
  EXPECT_EQ(p.count(in_group("returns", "path", "matched")), 0);  // the second solution matched none
  EXPECT_EQ(p.count(in_group("returns", "path", "return")), 2);
  c.returns_at = 0;
  EXPECT_EQ(returns_pose(s.in, c)->x, 0.5);
  s.in.truth.reset();
  EXPECT_FALSE(returns_pose(s.in, c).has_value());
  parse(render_svg_document(s.in, c), p);
  EXPECT_EQ(p.count("//g[@class='returns']"), 0);  // nowhere to hang them
}

TEST(Render, LocalMapIsDrawnAtItsPose) {
  KnownScene s;
  FeatureMap local;
  local.features.push_back({Target::plane({0, 0}, {1, 0}), {}});
  local.features.push_back({Target::corner({1, 0}), {}});
  s.in.local_map = &local;
  s.in.local_pose = {1.0, 1.0, std::numbers::pi / 2};  // the local x axis along the map's y
  Parsed p;
  parse(render_svg_document(s.in), p);
  EXPECT_EQ(p.count(in_group("local", "line", "plane")), 1);
  EXPECT_EQ(p.count(in_group("local", "rect", "corner")), 1);
  EXPECT_EQ(p.count(in_group("map", "line", "plane")), 4);
  const pugi::xml_node l = p.node(in_group("local", "line", "plane"));
  EXPECT_NEAR(attr(l, "x1"), attr(l, "x2"), 0.05);  // vertical on the page
  EXPECT_GT(attr(l, "y1"), attr(l, "y2") + 10.0);   // from (1, 1) up to (1, 2)
}

TEST(Render, LargeMapsKeepMarksReadable) {
  const testing::TestScene corridor = testing::corridor(250.0);
  RelocationResult result;
  result.solutions.push_back({{20.0, 1.1, 0.0}, 6, 0.02, 1, {}, {}});
  RenderInput in;
  in.map = &corridor.map;
  in.result = &result;
  RenderConfig c;
  Parsed p;
  parse(render_svg_document(in, c), p);
  EXPECT_EQ(attr(p.doc.document_element(), "width"), c.width);
  const double wall = attr(p.node("//g[@class='map']/g[1]"), "stroke-width");
  EXPECT_GE(wall, 1.0);
  EXPECT_LE(wall, 3.0);
  const pugi::xml_node robot = p.node("//g[@class='solution']/circle");
  EXPECT_GE(attr(robot, "r"), 5.0);  // 0.26 m would be under a pixel
  const pugi::xml_node corner = p.node(in_group("map", "rect", "corner"));
  EXPECT_GE(attr(corner, "width"), 2.0);
  EXPECT_LE(attr(corner, "width"), 10.0);
  // And a small room gets thicker walls, capped.
  const testing::TestScene room = testing::rectangle_room(2.0, 1.5);
  in.map = &room.map;
  in.result = nullptr;
  parse(render_svg_document(in, c), p);
  EXPECT_EQ(attr(p.node("//g[@class='map']/g[1]"), "stroke-width"), 3.0);
}

TEST(Render, TextIsEscaped) {
  KnownScene s;
  RenderConfig c;
  c.title = "a <b> & \"c\"";
  Parsed p;
  parse(render_svg_document(s.in, c), p);
  EXPECT_STREQ(p.node("/svg/text").child_value(), "a <b> & \"c\"");
}

TEST(Render, BadConfigThrows) {
  KnownScene s;
  RenderConfig c;
  c.width = 0;
  EXPECT_THROW(render_svg_document(s.in, c), ConfigError);
  c = {};
  c.view = Eigen::AlignedBox2d(Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 2));
  EXPECT_THROW(render_svg_document(s.in, c), ConfigError);
  RenderInput none;
  EXPECT_THROW(render_svg_document(none), ConfigError);
}

// `echoloc render` in process: relocate-and-draw, and drawing a result read back.
struct Cli {
  std::string out, err;
  int run(std::vector<std::string> args) {
    testing::CliRun r = testing::run_in_process(std::move(args));
    out = std::move(r.out);
    err = std::move(r.err);
    return r.code;
  }
};

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("echoloc-render-test-" + std::to_string(::getpid()) + "-" + name))
      .string();
}

TEST(RenderCommand, DrawsAResultReadBack) {
  KnownScene s;
  const std::string result_path = temp_file("result.json"), svg_path = temp_file("out.svg");
  std::ofstream(result_path) << result_json(0, 0, s.result, 1.0, s.map, s.obs).dump();
  Cli cli;
  ASSERT_EQ(cli.run({"render", "--map", kData + "/good-map.json", "--log", kData + "/good-log.json", "--result",
                     result_path, "--out", svg_path}),
            0)
      << cli.err;
  std::ifstream in(svg_path);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Parsed p;
  parse(svg, p);
  EXPECT_EQ(p.count(in_group("solutions", "g", "solution")), 2);
  EXPECT_EQ(p.count(in_group("returns", "path", "matched")), 2);
  EXPECT_EQ(p.count("//g[@class='truth']"), 1);

  // The result names frame 0: asking for frame 2 is a usage error.
  EXPECT_EQ(cli.run({"render", "--map", kData + "/good-map.json", "--log", kData + "/good-log.json", "--result",
                     result_path, "--frame", "2", "--out", svg_path}),
            2);
  // A result matching a feature the map does not have: one line naming the result file.
  RelocationResult bad = s.result;
  bad.solutions[0].assignment[0].target = 99;
  std::ofstream(result_path) << result_json(0, 0, bad, 1.0, s.map, s.obs).dump();
  EXPECT_EQ(cli.run({"render", "--map", kData + "/good-map.json", "--log", kData + "/good-log.json", "--result",
                     result_path, "--out", svg_path}),
            1);
  EXPECT_EQ(cli.err,
            "echoloc: " + result_path + ": solution 0: matched 0: feature 99 is not in the map (8 features)\n");
  std::filesystem::remove(result_path);
  std::filesystem::remove(svg_path);
}

TEST(RenderCommand, RelocatesWhenGivenNoResult) {
  Cli cli;
  ASSERT_EQ(cli.run({"render", "--map", kData + "/good-map.json", "--log", kData + "/good-log.json", "--frames", "0:2",
                     "--min-matches", "2", "--local-map", "--out", "-"}),
            0)
      << cli.err;
  Parsed p;
  parse(cli.out, p);
  EXPECT_EQ(p.count(in_group("map", "line", "plane")), 4);
  EXPECT_EQ(p.count("//g[@class='truth']"), 1);  // frame 2 has truth
  EXPECT_EQ(p.count("//g[@class='solutions']"), 1);
  EXPECT_EQ(p.count("//g[@class='local']"), 1);
  EXPECT_EQ(cli.run({"render", "--map", kData + "/good-map.json", "--log", kData + "/good-log.json", "--out", "-"}), 2);
  EXPECT_EQ(cli.run({"render", "--map", kData + "/good-map.json", "--view", "1,2,3", "--out", "-"}), 2);
}

}  // namespace
}  // namespace echoloc
