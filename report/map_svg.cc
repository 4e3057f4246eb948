#include "report/map_svg.h"

#include <cmath>
#include <cstdint>
#include <unordered_set>

#include <Eigen/Geometry>

#include "report/svg.h"

namespace echoloc {

using svg::num;

namespace {

// The box drawn: the points and the features, with a margin.
Eigen::AlignedBox2d drawn_box(const FeatureMap& map, std::span<const ScanPoints> scans) {
  Eigen::AlignedBox2d box;
  for (const ScanPoints& s : scans)
    for (const Eigen::Vector2d& p : s.points) box.extend(p);
  for (const Feature& f : map.features) {
    box.extend(f.target.a);
    if (f.target.type == TargetType::Plane) box.extend(f.target.b);
  }
  if (box.isEmpty()) box = Eigen::AlignedBox2d(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());
  const double margin = 0.02 * box.sizes().maxCoeff() + 0.5;
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

// Laser points, one dot per `dot` square (px: metres per pixel).
void add_laser_points(pugi::xml_node root, std::span<const ScanPoints> scans, double dot, double px) {
  std::unordered_set<std::int64_t> cells;
  std::string dots;
  for (const ScanPoints& s : scans)
    for (const Eigen::Vector2d& p : s.points) {
      const auto i = static_cast<std::int64_t>(std::floor(p.x() / dot)),
                 j = static_cast<std::int64_t>(std::floor(p.y() / dot));
      if (cells.insert((i << 32) ^ (j & 0xffffffff)).second)
        dots += svg::cat({"M", num(p.x()), " ", num(-p.y()), "h0"});
    }
  svg::add(
      root, "path",
      {{"stroke", "#999"}, {"stroke-linecap", "round"}, {"stroke-width", num(std::max(dot, 1.2 * px))}, {"d", dots}});
}

// One feature: walls as lines, corners and edges as dots, cylinders as circles.
void add_feature(pugi::xml_node root, const Target& t, double px) {
  const std::string r = num(2.5 * px), w = num(1.5 * px);
  switch (t.type) {
    case TargetType::Plane:
      svg::add(root, "line",
               {{"x1", num(t.a.x())},
                {"y1", num(-t.a.y())},
                {"x2", num(t.b.x())},
                {"y2", num(-t.b.y())},
                {"stroke", "#1f5fbf"},
                {"stroke-width", w}});
      break;
    case TargetType::Corner:
    case TargetType::Edge:
      svg::add(root, "circle",
               {{"cx", num(t.a.x())},
                {"cy", num(-t.a.y())},
                {"r", r},
                {"fill", t.type == TargetType::Corner ? "#d62728" : "#ff9f1c"}});
      break;
    case TargetType::Cylinder:
      svg::add(root, "circle",
               {{"cx", num(t.a.x())},
                {"cy", num(-t.a.y())},
                {"r", num(t.radius)},
                {"fill", "none"},
                {"stroke", "#2ca02c"},
                {"stroke-width", w}});
      break;
  }
}

}  // namespace

void draw_features(pugi::xml_node root, const FeatureMap& map, double px) {
  for (const Feature& f : map.features) add_feature(root, f.target, px);
}

std::string map_svg(const FeatureMap& map, std::span<const ScanPoints> scans, double dot) {
  const Eigen::AlignedBox2d box = drawn_box(map, scans);
  const double width_px = 1600.0, px = box.sizes().x() / width_px;  // metres per pixel
  const double height_px = std::ceil(box.sizes().y() / px);

  // World coordinates with y up: the view box spans the map, y flipped in every coordinate.
  pugi::xml_document doc;
  pugi::xml_node root = svg::open_svg(doc, width_px, height_px);
  root.attribute("viewBox").set_value(
      svg::cat({num(box.min().x()), " ", num(-box.max().y()), " ", num(box.sizes().x()), " ", num(box.sizes().y())})
          .c_str());
  svg::add_text(root, "title",
                map.name + ": " + std::to_string(map.features.size()) + " features over the laser points");
  svg::add(root, "rect",
           {{"x", num(box.min().x())},
            {"y", num(-box.max().y())},
            {"width", num(box.sizes().x())},
            {"height", num(box.sizes().y())},
            {"fill", "white"}});
  add_laser_points(root, scans, dot, px);
  draw_features(root, map, px);
  // Legend, top left.
  const double size = 14.0 * px;
  svg::add_text(
      root, "text",
      map.name + ": walls (blue), corners (red), edges (orange), cylinders (green) over the laser points (grey)",
      {{"x", num(box.min().x() + 10.0 * px)},
       {"y", num(-(box.max().y() - 10.0 * px - size))},
       {"font-size", num(size)}});
  return svg::to_string(doc);
}

}  // namespace echoloc
