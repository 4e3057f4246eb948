#include "report/render.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/errors.h"
#include "geometry/sonar_model.h"
#include "report/svg.h"

namespace echoloc {
namespace {

using svg::add;
using svg::num;
using P = Eigen::Vector2d;

constexpr double kMargin = 24.0;  // pixels around the map
constexpr double kTitle = 24.0;   // pixels of the title line
constexpr double kRow = 22.0;     // pixels per legend row
constexpr double kFont = 12.0;    // pixels

namespace colour {
constexpr const char* wall = "#333333";
constexpr const char* corner = "#1f77b4";
constexpr const char* edge = "#ff7f0e";
constexpr const char* cylinder = "#8c564b";
constexpr const char* cylinder_fill = "#eadbd3";
constexpr const char* ret = "#a0a0a0";
constexpr const char* matched = "#d62728";
constexpr const char* best = "#1f4fd1";
constexpr const char* other = "#8e44ad";
constexpr const char* truth = "#2ca02c";
constexpr const char* local = "#e377c2";
}  // namespace colour

// Map metres to picture pixels: x right, y down, the view's top-left corner at (left, top).
struct Canvas {
  Eigen::AlignedBox2d view;
  double scale = 1.0, left = kMargin, top = kMargin;

  P operator()(const P& p) const {
    return {left + (p.x() - view.min().x()) * scale, top + (view.max().y() - p.y()) * scale};
  }
  // A length of `metres` on the map in pixels, kept within [lo, hi] so marks stay readable.
  double px(double metres, double lo, double hi) const { return std::clamp(metres * scale, lo, hi); }
};

// Drawing in pixels. Map angles are counter-clockwise with y up, so on the page a direction a
// is (cos a, -sin a).
P dir(double a) { return {std::cos(a), -std::sin(a)}; }

// Sets the class attribute (none for a null or empty cls: legend symbols).
void classed(pugi::xml_node n, const char* cls) {
  if (cls && *cls) n.append_attribute("class").set_value(cls);
}
void line(pugi::xml_node g, const P& a, const P& b, const char* cls = nullptr) {
  classed(add(g, "line", {{"x1", num(a.x())}, {"y1", num(a.y())}, {"x2", num(b.x())}, {"y2", num(b.y())}}), cls);
}
void square(pugi::xml_node g, const P& p, double h, const char* cls) {
  classed(add(g, "rect", {{"x", num(p.x() - h)}, {"y", num(p.y() - h)}, {"width", num(2 * h)}, {"height", num(2 * h)}}),
          cls);
}
void diamond(pugi::xml_node g, const P& p, double h, const char* cls) {
  const std::string d = svg::cat({"M", num(p.x()), " ", num(p.y() - h), "L", num(p.x() + h), " ", num(p.y()), "L",
                                  num(p.x()), " ", num(p.y() + h), "L", num(p.x() - h), " ", num(p.y()), "Z"});
  classed(add(g, "path", {{"d", d}}), cls);
}
void circle(pugi::xml_node g, const P& p, double r, const char* cls) {
  classed(add(g, "circle", {{"cx", num(p.x())}, {"cy", num(p.y())}, {"r", num(r)}}), cls);
}
// The arc of radius r about c over map angles a0..a1 (counter-clockwise on the map, so against
// SVG's positive sweep on the page).
void arc(pugi::xml_node g, const P& c, double r, double a0, double a1, const char* cls) {
  const P p0 = c + r * dir(a0), p1 = c + r * dir(a1);
  const std::string d = svg::cat({"M", num(p0.x()), " ", num(p0.y()), "A", num(r), " ", num(r), " 0 ",
                                  a1 - a0 > std::numbers::pi ? "1" : "0", " 0 ", num(p1.x()), " ", num(p1.y())});
  classed(add(g, "path", {{"d", d}}), cls);
}
// A robot: its outline, a line from the centre to the rim along its heading, and a label.
// The label goes above and right of the outline, or (the truth) below, so the two never overlap.
void robot(pugi::xml_node parent, const P& p, double theta, double r, const char* cls, const char* stroke,
           const std::string& label, bool dashed) {
  pugi::xml_node g = add(parent, "g", {{"stroke", stroke}, {"fill", "none"}, {"stroke-width", "1.5"}});
  classed(g, cls);
  if (dashed) g.append_attribute("stroke-dasharray").set_value("4 2");
  circle(g, p, r, "outline");
  line(g, p, p + r * dir(theta));
  if (!label.empty())
    svg::add_text(g, "text", label,
                  {{"x", num(p.x() + 0.75 * r + 2)},
                   {"y", num(dashed ? p.y() + 0.75 * r + kFont : p.y() - 0.75 * r - 2)},
                   {"fill", stroke},
                   {"stroke", "none"},
                   {"font-size", num(kFont)},
                   {"font-weight", "bold"}});
}

// One feature of `map` (in its own frame, placed at `at`).
void feature(pugi::xml_node g, const Target& t, const Pose2& at, const Canvas& c) {
  const double h = c.px(0.08, 1.2, 5.0);
  switch (t.type) {
    case TargetType::Plane:
      line(g, c(at.transform(t.a)), c(at.transform(t.b)), "plane");
      break;
    case TargetType::Corner:
      square(g, c(at.transform(t.a)), h, "corner");
      break;
    case TargetType::Edge:
      diamond(g, c(at.transform(t.a)), 1.3 * h, "edge");
      break;
    case TargetType::Cylinder:
      circle(g, c(at.transform(t.a)), std::max(2.0, t.radius * c.scale), "cylinder");
      break;
  }
}

void features(pugi::xml_node parent, const FeatureMap& map, const Pose2& at, const Canvas& c, const char* cls,
              bool local) {
  const double wall = c.px(0.04, 1.0, 3.0) * (local ? 1.6 : 1.0);
  pugi::xml_node g = add(parent, "g", {{"class", cls}, {"stroke-linecap", "round"}});
  if (local) g.append_attribute("opacity").set_value("0.8");
  pugi::xml_node planes = add(g, "g", {{"stroke", local ? colour::local : colour::wall}, {"stroke-width", num(wall)}});
  pugi::xml_node cylinders = add(g, "g",
                                 {{"stroke", local ? colour::local : colour::cylinder},
                                  {"fill", local ? "none" : colour::cylinder_fill},
                                  {"stroke-width", "1"}});
  pugi::xml_node corners = add(g, "g", {{"fill", local ? colour::local : colour::corner}});
  pugi::xml_node edges = add(g, "g", {{"fill", local ? colour::local : colour::edge}});
  pugi::xml_node groups[4] = {planes, corners, edges, cylinders};  // by TargetType
  // Features wholly outside the view are left out (a --view of a large map stays small).
  const Eigen::AlignedBox2d view(c.view.min() - P(1, 1), c.view.max() + P(1, 1));
  for (const Feature& f : map.features) {
    const Target& t = f.target;
    Eigen::AlignedBox2d box(at.transform(t.a));
    box.extend(at.transform(t.type == TargetType::Plane ? t.b : t.a));
    if (view.intersects(Eigen::AlignedBox2d(box.min() - P(t.radius, t.radius), box.max() + P(t.radius, t.radius))))
      feature(groups[static_cast<int>(t.type)], t, at, c);
  }
}

// Every return as the arc of its cone (beta) at its range; matched returns highlighted, each
// linked from its sensor to the reflection point on the feature the solution matched it with.
void returns(pugi::xml_node parent, const RenderInput& in, const Pose2& robot_pose, const Solution* solution,
             const RenderConfig& config, const Canvas& c) {
  std::vector<int> target(in.observations.size(), -1);
  if (solution)
    for (const Match& m : solution->assignment)
      if (m.observation >= 0 && m.observation < static_cast<int>(target.size())) target[m.observation] = m.target;
  const double width = c.px(0.02, 0.75, 2.0);
  // A segment has hundreds of returns: fade them so the map and the local map still show.
  const double n = static_cast<double>(in.observations.size());
  pugi::xml_node g = add(parent, "g", {{"class", "returns"}, {"fill", "none"}});
  if (n > 60) g.append_attribute("opacity").set_value(num(std::max(0.15, std::sqrt(60 / n))).c_str());
  pugi::xml_node links =
      add(g, "g", {{"stroke", colour::matched}, {"stroke-width", num(0.6 * width)}, {"stroke-dasharray", "3 2"}});
  pugi::xml_node unmatched = add(g, "g", {{"stroke", colour::ret}, {"stroke-width", num(width)}});
  pugi::xml_node hits = add(g, "g", {{"stroke", colour::matched}, {"stroke-width", num(1.6 * width)}});
  const bool segment = !in.observations.empty() && in.observations.front().frame != in.observations.back().frame;
  for (std::size_t i = 0; i < in.observations.size(); ++i) {
    const Observation& o = in.observations[i];
    const Pose2 sensor = robot_pose.compose(o.sensor);  // the sensor in the map frame
    const P s = c(sensor.translation());
    const bool hit = target[i] >= 0 && target[i] < static_cast<int>(in.map->features.size());
    arc(hit ? hits : unmatched, s, o.range * c.scale, sensor.theta - config.beta / 2, sensor.theta + config.beta / 2,
        hit ? "return matched" : "return");
    if (segment) circle(unmatched, s, 0.8, "sensor");
    if (hit) {
      const P q = c(reflection(sensor.translation(), in.map->features[target[i]].target).point);
      line(links, s, q, "link");
      circle(links, q, 1.5 * width, "reflection");
    }
  }
}

// The largest of 1, 2, 5 x 10^k metres at most `metres`.
double nice_length(double metres) {
  const double p = std::pow(10.0, std::floor(std::log10(metres)));
  for (const double m : {5.0, 2.0, 1.0})
    if (m * p <= metres) return m * p;
  return p;
}

std::string metres_text(double m) { return m >= 1.0 ? num(m) + " m" : num(m * 100.0) + " cm"; }

// A row of the legend: its label and the symbol drawn (0-3: the feature types, 4 a return,
// 5 a matched return, 6 a solution, 7 the truth, 8 the local map).
struct LegendItem {
  const char* label;
  int kind;
};

// The legend's rows: the symbols the picture holds.
std::vector<LegendItem> legend_items(const RenderInput& in) {
  bool has[4] = {false, false, false, false};
  for (const Feature& f : in.map->features) has[static_cast<int>(f.target.type)] = true;
  const bool solutions = in.result && !in.result->solutions.empty();
  std::vector<LegendItem> items;
  const char* names[4] = {"plane", "corner", "edge", "cylinder"};
  for (int k = 0; k < 4; ++k)
    if (has[k]) items.push_back({names[k], k});
  if (!in.observations.empty()) {
    items.push_back({"return (arc of beta)", 4});
    if (solutions) items.push_back({"matched return -> feature", 5});
  }
  if (solutions) items.push_back({"solution (rank)", 6});
  if (in.truth) items.push_back({"truth", 7});
  if (in.local_map) items.push_back({"local map", 8});
  return items;
}

// The symbol of a legend item of `kind`, centred at p.
void legend_symbol(pugi::xml_node s, int kind, const P& p) {
  switch (kind) {
    case 0:
      s.append_attribute("stroke").set_value(colour::wall);
      s.append_attribute("stroke-width").set_value("2");
      line(s, p - P(9, 0), p + P(9, 0));
      break;
    case 1:
      s.append_attribute("fill").set_value(colour::corner);
      square(s, p, 4, nullptr);
      break;
    case 2:
      s.append_attribute("fill").set_value(colour::edge);
      diamond(s, p, 5, nullptr);
      break;
    case 3:
      s.append_attribute("fill").set_value(colour::cylinder_fill);
      s.append_attribute("stroke").set_value(colour::cylinder);
      circle(s, p, 5, nullptr);
      break;
    case 4:
      s.append_attribute("fill").set_value("none");
      s.append_attribute("stroke").set_value(colour::ret);
      arc(s, p - P(12, 0), 18, -0.5, 0.5, nullptr);
      break;
    case 5:
      s.append_attribute("fill").set_value("none");
      s.append_attribute("stroke").set_value(colour::matched);
      s.append_attribute("stroke-width").set_value("1.5");
      arc(s, p - P(12, 0), 18, -0.5, 0.5, nullptr);
      break;
    case 6:
      robot(s, p, 0.0, 6, "", colour::best, "", false);
      break;
    case 7:
      robot(s, p, 0.0, 6, "", colour::truth, "", true);
      break;
    case 8:
      s.append_attribute("stroke").set_value(colour::local);
      s.append_attribute("stroke-width").set_value("3");
      line(s, p - P(9, 0), p + P(9, 0));
      break;
  }
}

// A scale bar of bar_m metres, right-aligned on the legend's first row.
void scale_bar(pugi::xml_node g, const Canvas& c, double width, double y0, double bar_m) {
  const double x1 = width - kMargin, x0 = x1 - bar_m * c.scale, yb = y0 + kRow / 2 + 2;
  pugi::xml_node s = add(g, "g", {{"class", "scale"}, {"stroke", "#222222"}, {"stroke-width", "1.5"}});
  line(s, {x0, yb}, {x1, yb});
  line(s, {x0, yb - 4}, {x0, yb + 4});
  line(s, {x1, yb - 4}, {x1, yb + 4});
  svg::add_text(s, "text", metres_text(bar_m),
                {{"x", num((x0 + x1) / 2)},
                 {"y", num(yb - 6)},
                 {"stroke", "none"},
                 {"fill", "#222222"},
                 {"text-anchor", "middle"}});
}

// The legend (the symbols present) and a scale bar, in rows below the map.
double legend(pugi::xml_node parent, const RenderInput& in, const Canvas& c, double width, double y0, bool draw) {
  const std::vector<LegendItem> items = legend_items(in);
  const double bar_px = std::min(160.0, 0.3 * width);
  const double bar_m = nice_length(bar_px / c.scale);
  pugi::xml_node g = draw ? add(parent, "g", {{"class", "legend"}, {"font-size", num(kFont)}}) : parent;
  double x = kMargin, y = y0 + kRow / 2;
  const double right = width - kMargin - bar_px - 16;
  for (const LegendItem& it : items) {
    const double w = 34 + 7.0 * std::string(it.label).size();
    if (x + w > right && x > kMargin) {
      x = kMargin;
      y += kRow;
    }
    if (draw) {
      legend_symbol(add(g, "g"), it.kind, P{x + 9, y});
      svg::add_text(g, "text", it.label, {{"x", num(x + 24)}, {"y", num(y + 4)}, {"fill", "#222222"}});
    }
    x += w;
  }
  if (draw) scale_bar(g, c, width, y0, bar_m);
  return y + kRow / 2 - y0 + 6;  // the legend's height
}

// The part of the map shown: the map, the truth, the solutions drawn and the local map.
Eigen::AlignedBox2d default_view(const RenderInput& in, const RenderConfig& config) {
  Eigen::AlignedBox2d box;
  auto extend = [&](const Target& t, const Pose2& at) {
    const double r = t.type == TargetType::Cylinder ? t.radius : 0.0;
    box.extend(at.transform(t.a) + P(r, r));
    box.extend(at.transform(t.a) - P(r, r));
    if (t.type == TargetType::Plane) box.extend(at.transform(t.b));
  };
  for (const Feature& f : in.map->features) extend(f.target, Pose2{});
  if (in.local_map)
    for (const Feature& f : in.local_map->features) extend(f.target, in.local_pose);
  const double r = config.robot_radius + 0.3;
  auto extend_robot = [&](const Pose2& p) {
    box.extend(p.translation() + P(r, r));
    box.extend(p.translation() - P(r, r));
  };
  if (in.truth) extend_robot(*in.truth);
  if (in.result)
    for (std::size_t k = 0; k < in.result->solutions.size() && static_cast<int>(k) < config.max_solutions; ++k)
      extend_robot(in.result->solutions[k].pose);
  const double pad = std::max(0.3, 0.01 * box.diagonal().norm());
  return Eigen::AlignedBox2d(box.min() - P(pad, pad), box.max() + P(pad, pad));
}

}  // namespace

std::optional<Pose2> returns_pose(const RenderInput& in, const RenderConfig& config) {
  if (in.result && config.returns_at >= 1 && config.returns_at <= static_cast<int>(in.result->solutions.size()))
    return in.result->solutions[config.returns_at - 1].pose;
  return in.truth;
}

pugi::xml_node render_svg(pugi::xml_node parent, const RenderInput& in, const RenderConfig& config) {
  if (!in.map || in.map->features.empty()) throw ConfigError("render: a map with features is required");
  if (!(config.width >= 100.0 && config.width <= 20000.0))
    throw ConfigError("render: width must be in [100, 20000] pixels");
  if (!(config.beta > 0.0 && config.beta < 2 * std::numbers::pi))
    throw ConfigError("render: beta must be in (0, 360) degrees");
  if (!(config.robot_radius > 0.0) || config.max_solutions < 0 || config.returns_at < 0)
    throw ConfigError("render: robot_radius > 0, max_solutions >= 0 and returns_at >= 0 are required");
  Canvas c;
  c.view = config.view ? *config.view : default_view(in, config);
  const P size = c.view.sizes();
  if (!(size.x() > 0.0 && size.y() > 0.0 && size.allFinite()))
    throw ConfigError("render: the view must have a positive width and height");
  c.scale = (config.width - 2 * kMargin) / size.x();
  const double title = config.title.empty() ? 0.0 : kTitle;
  const double map_height = std::min(size.y() * c.scale + 2 * kMargin, 4.0 * config.width);
  const double legend_height = legend(parent, in, c, config.width, 0, false);
  pugi::xml_node root = svg::open_svg(parent, config.width, title + map_height + legend_height);
  add(root, "rect", {{"width", "100%"}, {"height", "100%"}, {"fill", "white"}});
  if (title > 0.0)
    svg::add_text(root, "text", config.title,
                  {{"x", num(kMargin)}, {"y", num(kTitle - 7)}, {"font-size", "14"}, {"fill", "#222222"}});

  // The map area is a nested <svg>: it clips arcs that reach past the view without needing ids,
  // which must be unique when several pictures share one HTML page.
  pugi::xml_node area =
      add(root, "svg", {{"x", "0"}, {"y", num(title)}, {"width", num(config.width)}, {"height", num(map_height)}});
  features(area, *in.map, Pose2{}, c, "map", false);
  const std::optional<Pose2> at = returns_pose(in, config);
  const bool at_solution =
      at && in.result && config.returns_at >= 1 && config.returns_at <= static_cast<int>(in.result->solutions.size());
  if (at && !in.observations.empty())
    returns(area, in, *at, at_solution ? &in.result->solutions[config.returns_at - 1] : nullptr, config, c);
  if (in.local_map) features(area, *in.local_map, in.local_pose, c, "local", true);

  const double r = std::max(5.0, config.robot_radius * c.scale);
  if (in.truth) robot(area, c(in.truth->translation()), in.truth->theta, r, "truth", colour::truth, "truth", true);
  if (in.result) {
    pugi::xml_node g = add(area, "g", {{"class", "solutions"}});
    const int n = std::min<int>(config.max_solutions, static_cast<int>(in.result->solutions.size()));
    for (int k = n - 1; k >= 0; --k) {  // the best drawn last, on top
      const Pose2& p = in.result->solutions[k].pose;
      robot(g, c(p.translation()), p.theta, r, "solution", k == 0 ? colour::best : colour::other, std::to_string(k + 1),
            false);
    }
  }
  legend(root, in, c, config.width, title + map_height, true);
  return root;
}

std::string render_svg_document(const RenderInput& in, const RenderConfig& config) {
  pugi::xml_document doc;
  render_svg(doc, in, config);
  return svg::to_string(doc);
}

}  // namespace echoloc
