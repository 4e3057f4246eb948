#include "pipeline/map_svg.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <unordered_set>

namespace echoloc {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string xy(const Eigen::Vector2d& p) { return num(p.x()) + " " + num(-p.y()); }  // y up

}  // namespace

std::string map_svg(const FeatureMap& map, std::span<const ScanPoints> scans, double dot) {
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
  const double width_px = 1600.0, px = box.sizes().x() / width_px;  // metres per pixel
  const double height_px = std::ceil(box.sizes().y() / px);

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width_px) + "\" height=\"" +
                    num(height_px) + "\" viewBox=\"" + num(box.min().x()) + " " + num(-box.max().y()) + " " +
                    num(box.sizes().x()) + " " + num(box.sizes().y()) + "\">\n";
  svg += "<title>" + escaped(map.name) + ": " + std::to_string(map.features.size()) + " features over the laser points</title>\n";
  svg += "<rect x=\"" + num(box.min().x()) + "\" y=\"" + num(-box.max().y()) + "\" width=\"" + num(box.sizes().x()) +
         "\" height=\"" + num(box.sizes().y()) + "\" fill=\"white\"/>\n";
  // Laser points, one dot per `dot` square.
  std::unordered_set<std::int64_t> cells;
  svg += "<path stroke=\"#999\" stroke-linecap=\"round\" stroke-width=\"" + num(std::max(dot, 1.2 * px)) + "\" d=\"";
  for (const ScanPoints& s : scans)
    for (const Eigen::Vector2d& p : s.points) {
      const auto i = static_cast<std::int64_t>(std::floor(p.x() / dot)), j = static_cast<std::int64_t>(std::floor(p.y() / dot));
      if (!cells.insert((i << 32) ^ (j & 0xffffffff)).second) continue;
      svg += 'M';
      svg += xy(p);
      svg += "h0";
    }
  svg += "\"/>\n";
  const std::string r = num(2.5 * px), w = num(1.5 * px);
  for (const Feature& f : map.features) {
    const Target& t = f.target;
    switch (t.type) {
      case TargetType::Plane:
        svg += "<line x1=\"" + num(t.a.x()) + "\" y1=\"" + num(-t.a.y()) + "\" x2=\"" + num(t.b.x()) + "\" y2=\"" +
               num(-t.b.y()) + "\" stroke=\"#1f5fbf\" stroke-width=\"" + w + "\"/>\n";
        break;
      case TargetType::Corner:
      case TargetType::Edge:
        svg += "<circle cx=\"" + num(t.a.x()) + "\" cy=\"" + num(-t.a.y()) + "\" r=\"" + r + "\" fill=\"" +
               (t.type == TargetType::Corner ? "#d62728" : "#ff9f1c") + "\"/>\n";
        break;
      case TargetType::Cylinder:
        svg += "<circle cx=\"" + num(t.a.x()) + "\" cy=\"" + num(-t.a.y()) + "\" r=\"" + num(t.radius) +
               "\" fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"" + w + "\"/>\n";
        break;
    }
  }
  // Legend, top left.
  const double size = 14.0 * px;
  const Eigen::Vector2d at(box.min().x() + 10.0 * px, box.max().y() - 10.0 * px - size);
  svg += "<text x=\"" + num(at.x()) + "\" y=\"" + num(-at.y()) + "\" font-family=\"sans-serif\" font-size=\"" +
         num(size) + "\">" + escaped(map.name) + ": walls (blue), corners (red), edges (orange), cylinders (green) over the "
         "laser points (grey)</text>\n";
  svg += "</svg>\n";
  return svg;
}

}  // namespace echoloc
