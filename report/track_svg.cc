#include "report/track_svg.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "report/map_svg.h"
#include "report/svg.h"

namespace echoloc {

using svg::num;

std::string track_svg(const FeatureMap& map, const SonarLog& log, const TrackResult& track) {
  Eigen::AlignedBox2d box;
  for (const Feature& f : map.features) {
    box.extend(f.target.a);
    if (f.target.type == TargetType::Plane) box.extend(f.target.b);
  }
  for (const TrackFrame& f : track.frames) {
    if (f.pose) box.extend(f.pose->translation());
    if (log.frames[f.frame].truth) box.extend(log.frames[f.frame].truth->translation());
  }
  if (box.isEmpty()) box = Eigen::AlignedBox2d(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());
  const double margin = 0.02 * box.sizes().maxCoeff() + 0.5;
  box.min().array() -= margin;
  box.max().array() += margin;
  const double width_px = 1600.0, px = box.sizes().x() / width_px;
  const double height_px = std::ceil(box.sizes().y() / px);
  pugi::xml_document doc;
  pugi::xml_node root = svg::open_svg(doc, width_px, height_px);
  root.attribute("viewBox").set_value(
      svg::cat({num(box.min().x()), " ", num(-box.max().y()), " ", num(box.sizes().x()), " ", num(box.sizes().y())})
          .c_str());
  svg::add_text(root, "title", map.name + ": a tracked drive of " + std::to_string(track.frames.size()) + " frames");
  svg::add(root, "rect",
           {{"x", num(box.min().x())},
            {"y", num(-box.max().y())},
            {"width", num(box.sizes().x())},
            {"height", num(box.sizes().y())},
            {"fill", "white"}});
  pugi::xml_node features = svg::add(root, "g", {{"class", "map"}, {"opacity", "0.6"}});
  draw_features(features, map, px);
  std::string truth;
  for (const TrackFrame& f : track.frames)
    if (const auto& t = log.frames[f.frame].truth)
      truth += svg::cat({truth.empty() ? "M" : "L", num(t->x), " ", num(-t->y)});
  if (!truth.empty())
    svg::add(root, "path",
             {{"class", "truth"},
              {"d", truth},
              {"fill", "none"},
              {"stroke", "#2ca02c"},
              {"stroke-width", num(2.0 * px)},
              {"stroke-dasharray", num(6.0 * px) + " " + num(4.0 * px)}});
  pugi::xml_node poses = svg::add(root, "g", {{"class", "poses"}});
  for (const TrackFrame& f : track.frames) {
    if (!f.pose) continue;
    const char* colour = f.status == TrackStatus::Locked ? "#1f3fbf" : "#9b4fd0";
    if (f.status == TrackStatus::Locked && log.frames[f.frame].truth) {
      const Pose2& t = *log.frames[f.frame].truth;
      if (std::hypot(f.pose->x - t.x, f.pose->y - t.y) > 1.0 ||
          std::abs(wrap_angle(f.pose->theta - t.theta)) > 10.0 * std::numbers::pi / 180.0)
        colour = "#d62728";
    }
    svg::add(poses, "circle",
             {{"class", to_string(f.status)},
              {"cx", num(f.pose->x)},
              {"cy", num(-f.pose->y)},
              {"r", num(2.5 * px)},
              {"fill", colour}});
  }
  const int lock = track.stats.online_first_lock;
  if (lock >= 0 && track.frames[lock - track.frames.front().frame].pose) {
    const Pose2& p = *track.frames[lock - track.frames.front().frame].pose;
    svg::add(root, "circle",
             {{"class", "first-lock"},
              {"cx", num(p.x)},
              {"cy", num(-p.y)},
              {"r", num(9.0 * px)},
              {"fill", "none"},
              {"stroke", "black"},
              {"stroke-width", num(2.0 * px)}});
  }
  const double size = 14.0 * px;
  svg::add_text(root, "text",
                map.name +
                    ": truth (dashed green); frames locked (blue), ambiguous (violet), locked over 1 m / 10 deg off "
                    "(red); the first lock (ring)",
                {{"class", "legend"},
                 {"x", num(box.min().x() + 10.0 * px)},
                 {"y", num(-(box.max().y() - 10.0 * px - size))},
                 {"font-size", num(size)}});
  return svg::to_string(doc);
}

}  // namespace echoloc
