#include "report/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report/svg.h"

namespace echoloc {
namespace {

using svg::add;
using svg::add_text;
using svg::num;

constexpr const char* kInk = "#222222";
constexpr const char* kGrid = "#dddddd";

std::string tick_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string percent_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

void axis_line(pugi::xml_node g, double x1, double y1, double x2, double y2, const char* stroke) {
  add(g, "line", {{"x1", num(x1)}, {"y1", num(y1)}, {"x2", num(x2)}, {"y2", num(y2)}, {"stroke", stroke}});
}

}  // namespace

Outcome outcome(const SegmentOutcome& o) {
  if (o.correct_rank == 1) return Outcome::Top1;
  if (o.correct_rank > 1) return Outcome::LowerRank;
  return o.solutions > 0 ? Outcome::Wrong : Outcome::NoSolution;
}

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::Top1:
      return "top-1";
    case Outcome::LowerRank:
      return "lower rank";
    case Outcome::Wrong:
      return "wrong";
    case Outcome::NoSolution:
      return "no solution";
  }
  return "";
}

const char* colour(Outcome o) {
  switch (o) {
    case Outcome::Top1:
      return "#2ca02c";
    case Outcome::LowerRank:
      return "#ff9f1c";
    case Outcome::Wrong:
      return "#d62728";
    case Outcome::NoSolution:
      return "#999999";
  }
  return kInk;
}

pugi::xml_node outcome_plot(pugi::xml_node parent, const std::vector<SegmentOutcome>& outcomes) {
  const double width = 900, height = 170, left = 40, right = 150, top = 12, bottom = 32;
  const double w = width - left - right, h = height - top - bottom;
  pugi::xml_node root = svg::open_svg(parent, width, height);
  root.append_attribute("class").set_value("plot outcomes");
  root.append_attribute("font-size").set_value("11");
  int most = 1;
  for (const SegmentOutcome& o : outcomes) most = std::max(most, o.solutions);
  most = std::min(most, 10);  // taller bars are clipped at the top
  for (int k = 0; k <= most; k += most > 5 ? 2 : 1) {
    const double y = top + h - h * k / most;
    axis_line(root, left, y, left + w, y, kGrid);
    add_text(root, "text", std::to_string(k), {{"x", num(left - 6)}, {"y", num(y + 4)}, {"text-anchor", "end"}});
  }
  const double n = std::max<std::size_t>(1, outcomes.size());
  const double bar = w / n;
  pugi::xml_node bars = add(root, "g", {{"class", "bars"}});
  int counts[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const Outcome c = outcome(outcomes[i]);
    ++counts[static_cast<int>(c)];
    const double v = outcomes[i].solutions == 0 ? 0.3 : std::min(outcomes[i].solutions, most);
    add(bars, "rect",
        {{"x", num(left + i * bar)},
         {"y", num(top + h - h * v / most)},
         {"width", num(std::max(0.5, 0.85 * bar))},
         {"height", num(h * v / most)},
         {"fill", colour(c)}});
  }
  axis_line(root, left, top + h, left + w, top + h, kInk);
  for (int t = 0; t < 5 && !outcomes.empty(); ++t) {  // a few ticks, labelled with segments' last frames
    const std::size_t i =
        std::min(outcomes.size() - 1, static_cast<std::size_t>(t * (outcomes.size() - 1) / 4.0 + 0.5));
    add_text(root, "text", std::to_string(outcomes[i].last),
             {{"x", num(left + (i + 0.5) * bar)}, {"y", num(top + h + 14)}, {"text-anchor", "middle"}});
  }
  add_text(root, "text", "segments in log order (last frame); bar height: solutions",
           {{"x", num(left + w / 2)}, {"y", num(height - 4)}, {"text-anchor", "middle"}});
  for (int c = 0; c < 4; ++c) {
    const double y = top + 8 + 18 * c;
    add(root, "rect",
        {{"x", num(left + w + 16)},
         {"y", num(y - 8)},
         {"width", "10"},
         {"height", "10"},
         {"fill", colour(Outcome(c))}});
    add_text(root, "text", std::string(to_string(Outcome(c))) + " (" + std::to_string(counts[c]) + ")",
             {{"x", num(left + w + 32)}, {"y", num(y + 1)}});
  }
  return root;
}

pugi::xml_node cdf_plot(pugi::xml_node parent, const std::vector<double>& values, double threshold, double lo,
                        double hi, const std::string& x_label) {
  const double width = 440, height = 250, left = 44, right = 14, top = 14, bottom = 40;
  const double w = width - left - right, h = height - top - bottom;
  pugi::xml_node root = svg::open_svg(parent, width, height);
  root.append_attribute("class").set_value("plot cdf");
  root.append_attribute("font-size").set_value("11");
  const auto x_of = [&](double v) {
    const double u = (std::log10(std::clamp(v, lo, hi)) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
    return left + w * u;
  };
  const auto y_of = [&](double f) { return top + h * (1.0 - f); };
  for (double f = 0; f <= 1.0; f += 0.25) {
    axis_line(root, left, y_of(f), left + w, y_of(f), kGrid);
    add_text(root, "text", num(f), {{"x", num(left - 6)}, {"y", num(y_of(f) + 4)}, {"text-anchor", "end"}});
  }
  for (double d = std::pow(10.0, std::ceil(std::log10(lo) - 1e-9)); d <= hi * (1 + 1e-9); d *= 10) {
    axis_line(root, x_of(d), top, x_of(d), top + h, kGrid);
    add_text(root, "text", tick_text(d), {{"x", num(x_of(d))}, {"y", num(top + h + 14)}, {"text-anchor", "middle"}});
  }
  axis_line(root, left, top + h, left + w, top + h, kInk);
  axis_line(root, left, top, left, top + h, kInk);
  add_text(root, "text", x_label, {{"x", num(left + w / 2)}, {"y", num(height - 6)}, {"text-anchor", "middle"}});

  std::vector<double> v = values;
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  if (!v.empty()) {  // the empirical CDF as a staircase
    std::string d = svg::cat({"M", num(x_of(lo)), " ", num(y_of(0))});
    for (std::size_t i = 0; i < v.size(); ++i) d += svg::cat({"H", num(x_of(v[i])), "V", num(y_of((i + 1) / n))});
    d += svg::cat({"H", num(x_of(hi))});
    add(root, "path", {{"class", "cdf"}, {"d", d}, {"fill", "none"}, {"stroke", "#1f4fd1"}, {"stroke-width", "2"}});
  } else {
    add_text(root, "text", "no solutions",
             {{"x", num(left + w / 2)}, {"y", num(top + h / 2)}, {"text-anchor", "middle"}});
  }
  const double within = n > 0 ? std::upper_bound(v.begin(), v.end(), threshold) - v.begin() : 0;
  add(root, "line",
      {{"x1", num(x_of(threshold))},
       {"y1", num(top)},
       {"x2", num(x_of(threshold))},
       {"y2", num(top + h)},
       {"stroke", "#d62728"},
       {"stroke-dasharray", "4 3"}});
  add_text(root, "text",
           "threshold " + tick_text(threshold) + ": " + percent_text(n > 0 ? 100.0 * within / n : 0.0) + " % within",
           {{"x", num(x_of(threshold) + 4)}, {"y", num(top + 12)}, {"fill", "#d62728"}});
  return root;
}

}  // namespace echoloc
