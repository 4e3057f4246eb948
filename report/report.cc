#include "report/report.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "data/observations.h"
#include "geometry/errors.h"
#include "report/plots.h"
#include "report/svg.h"

namespace echoloc {
namespace {

using svg::add;
using svg::add_text;

constexpr double kDeg = 180.0 / std::numbers::pi;

// Style and script are written as DOM text, which escapes <, > and &: they use none of them
// (checked at compile time), so they reach the browser exactly as written.
constexpr bool plain(const char* s) {
  for (; *s; ++s)
    if (*s == '<' || *s == '>' || *s == '&') return false;
  return true;
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; color: #222; margin: 2em auto; max-width: 1000px; padding: 0 1em; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; } h3 { font-size: 1em; }
table { border-collapse: collapse; }
td, th { padding: 3px 10px; border-bottom: 1px solid #e3e3e3; text-align: right; }
td.text, th.text { text-align: left; }
table.segments th { cursor: pointer; background: #f3f3f3; user-select: none; }
table.segments th[data-order=up]::after { content: " \25B2"; }
table.segments th[data-order=down]::after { content: " \25BC"; }
td.top-1 { color: #2ca02c; } td.lower-rank { color: #c77700; } td.wrong { color: #d62728; } td.no-solution { color: #777; }
dl.details { display: grid; grid-template-columns: max-content auto; gap: 2px 1em; }
dl.details dd { margin: 0; font-family: monospace; }
.plots svg { margin: 0 1em 1em 0; border: 1px solid #eee; }
section.case { margin: 1.5em 0 2.5em 0; }
section.case svg { border: 1px solid #eee; max-width: 100%; height: auto; }
)";

// Sorts the segment table by the clicked column (numbers by data-v, blanks last), toggling the
// order; marks the table data-ready once wired (the report test checks it).
constexpr const char* kScript = R"(
(function () {
  var table = document.getElementById('segments');
  if (!table) return;
  var body = table.tBodies[0];
  var heads = table.tHead.rows[0].cells;
  function value(row, c) {
    var v = row.cells[c].getAttribute('data-v');
    return v === null || v === '' ? NaN : Number(v);
  }
  Array.prototype.forEach.call(heads, function (th, c) {
    th.addEventListener('click', function () {
      var up = th.getAttribute('data-order') !== 'up';
      Array.prototype.forEach.call(heads, function (h) { h.removeAttribute('data-order'); });
      th.setAttribute('data-order', up ? 'up' : 'down');
      var numeric = th.getAttribute('data-type') === 'number';
      var rows = Array.prototype.slice.call(body.rows);
      rows.sort(function (a, b) {
        var d;
        if (numeric) {
          var x = value(a, c), y = value(b, c);
          if (isNaN(x) || isNaN(y)) return Number(isNaN(x)) - Number(isNaN(y));
          d = x - y;
        } else {
          d = a.cells[c].textContent.localeCompare(b.cells[c].textContent);
        }
        return up ? d : -d;
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
  table.setAttribute('data-ready', 'true');
})();
)";
static_assert(plain(kStyle) && plain(kScript), "style and script must not contain <, > or &");

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string percent(int n, int of) { return std::to_string(n) + " (" + fixed(of ? 100.0 * n / of : 0.0, 1) + " %)"; }

void row(pugi::xml_node table, const std::string& what, const std::string& value) {
  pugi::xml_node tr = add(table, "tr");
  add_text(tr, "th", what, {{"class", "text"}});
  add_text(tr, "td", value);
}

void summary_section(pugi::xml_node body, const EvaluationSummary& s) {
  add_text(body, "h2", "Summary");
  pugi::xml_node t = add(add(body, "table", {{"class", "summary"}}), "tbody");
  row(t, "segments", std::to_string(s.segments));
  row(t, "top-1 success", percent(s.top1, s.segments));
  row(t, "top-3 success", percent(s.top3, s.segments));
  row(t, "no solution", std::to_string(s.no_solution));
  row(t, "one place named, of them wrong (> 1 m / 10 deg)",
      std::to_string(s.one_place) + ", " + std::to_string(s.one_place_wrong));
  row(t, "incomplete (deadline)", std::to_string(s.incomplete));
  row(t, "median position error (top-1)", fixed(s.median_position_error, 3) + " m");
  row(t, "median heading error (top-1)", fixed(s.median_heading_error * kDeg, 2) + " deg");
  row(t, "solutions per relocation", "median " + fixed(s.median_solutions, 0) + ", mean " + fixed(s.mean_solutions, 2));
  row(t, "time per relocation", "median " + fixed(s.median_ms, 1) + " ms, p95 " + fixed(s.p95_ms, 1) + " ms");
  row(t, "CPU time", "median " + fixed(s.median_cpu_ms, 1) + " ms, total " + fixed(s.total_cpu_ms / 1000.0, 1) + " s");
}

void plots_section(pugi::xml_node body, const std::vector<SegmentOutcome>& outcomes, const EvaluationConfig& ec) {
  add_text(body, "h2", "Success along the log");
  outcome_plot(add(body, "div", {{"class", "plots"}}), outcomes);
  add_text(body, "h2", "Errors of the top solution");
  std::vector<double> position, heading;
  for (const SegmentOutcome& o : outcomes)
    if (o.solutions > 0) {
      position.push_back(o.position_error);
      heading.push_back(o.heading_error * kDeg);
    }
  pugi::xml_node div = add(body, "div", {{"class", "plots"}});
  cdf_plot(div, position, ec.success_xy, 1e-3, 100.0, "position error (m), fraction of segments with a solution");
  cdf_plot(div, heading, ec.success_theta * kDeg, 1e-2, 180.0,
           "heading error (deg), fraction of segments with a solution");
}

std::string case_id(std::size_t i) { return std::string("case-").append(std::to_string(i)); }

void segments_section(pugi::xml_node body, const std::vector<SegmentOutcome>& outcomes,
                      const std::vector<bool>& drawn) {
  add_text(body, "h2", "Segments");
  add_text(body, "p", "Click a column to sort by it; a picture link leads to the case below.");
  pugi::xml_node table = add(body, "table", {{"id", "segments"}, {"class", "segments"}});
  pugi::xml_node head = add(add(table, "thead"), "tr");
  const char* columns[][2] = {{"#", "number"},
                              {"frames", "number"},
                              {"outcome", "text"},
                              {"solutions", "number"},
                              {"correct rank", "number"},
                              {"position error (m)", "number"},
                              {"heading error (deg)", "number"},
                              {"time (ms)", "number"},
                              {"picture", "text"}};
  for (const auto& c : columns) add_text(head, "th", c[0], {{"data-type", c[1]}, {"class", c[1]}});
  pugi::xml_node tbody = add(table, "tbody");
  auto cell = [](pugi::xml_node tr, const std::string& text, double v) {
    add_text(tr, "td", text, {{"data-v", std::isfinite(v) ? fixed(v, 6) : ""}});
  };
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const SegmentOutcome& o = outcomes[i];
    pugi::xml_node tr = add(tbody, "tr");
    cell(tr, std::to_string(i), double(i));
    cell(tr, o.first == o.last ? std::to_string(o.last) : std::to_string(o.first) + ".." + std::to_string(o.last),
         o.last);
    const Outcome c = outcome(o);
    std::string cls = to_string(c);
    for (char& ch : cls) ch = ch == ' ' ? '-' : ch;
    add_text(tr, "td", to_string(c), {{"class", "text " + cls}});
    cell(tr, std::to_string(o.solutions), o.solutions);
    cell(tr, o.correct_rank ? std::to_string(o.correct_rank) : "-",
         o.correct_rank ? double(o.correct_rank) : std::numeric_limits<double>::quiet_NaN());
    cell(tr, fixed(o.position_error, 3), o.position_error);
    cell(tr, fixed(o.heading_error * kDeg, 2), o.heading_error * kDeg);
    cell(tr, fixed(o.elapsed_ms, 1), o.elapsed_ms);
    pugi::xml_node td = add(tr, "td", {{"class", "text"}});
    std::string href = "#";
    href += case_id(i);
    if (drawn[i])
      add_text(td, "a", "picture", {{"href", href}});
    else
      td.append_child(pugi::node_pcdata).set_value(pictured(o) ? "(not drawn)" : "-");
  }
}

void cases_section(pugi::xml_node body, const FeatureMap& map, const SonarLog& log,
                   const std::vector<SegmentOutcome>& outcomes, const std::vector<bool>& drawn,
                   const ReportConfig& config) {
  add_text(body, "h2", "Failures and ambiguous cases");
  int shown = 0, cases = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) cases += pictured(outcomes[i]);
  add_text(body, "p",
           std::to_string(cases) +
               " segments failed (top solution not correct) or were ambiguous (two or more "
               "solutions). Returns are drawn at the top solution (matched ones in red, linked to their "
               "feature), the truth dashed in green.");
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (!drawn[i]) continue;
    ++shown;
    const SegmentOutcome& o = outcomes[i];
    pugi::xml_node section = add(body, "section", {{"class", "case"}, {"id", case_id(i)}});
    const std::string frames = o.first == o.last ? "frame " + std::to_string(o.last)
                                                 : "frames " + std::to_string(o.first) + ".." + std::to_string(o.last);
    add_text(section, "h3",
             "Segment " + std::to_string(i) + ", " + frames + ": " + to_string(outcome(o)) + ", " +
                 std::to_string(o.solutions) + (o.solutions == 1 ? " solution" : " solutions"));
    if (o.solutions > 0)
      add_text(section, "p",
               "top solution off by " + fixed(o.position_error, 3) + " m and " + fixed(o.heading_error * kDeg, 1) +
                   " deg" + (o.correct_rank > 1 ? "; the correct pose ranks " + std::to_string(o.correct_rank) : ""));
    const std::vector<Observation> obs = observations(log, o.first, o.last);
    RenderInput in;
    in.map = &map;
    in.observations = obs;
    in.result = &o.result;
    in.truth = log.frames[o.last].truth;
    render_svg(section, in, config.render);
  }
  if (shown < cases)
    add_text(body, "p",
             std::to_string(cases - shown) + " more not drawn (at most " + std::to_string(config.max_pictures) + ").");
}

}  // namespace

bool pictured(const SegmentOutcome& o) { return o.correct_rank != 1 || o.solutions >= 2; }

std::string html_report(const FeatureMap& map, const SonarLog& log, const std::vector<SegmentOutcome>& outcomes,
                        const ReportConfig& config) {
  if (config.max_pictures < 0) throw ConfigError("report: max_pictures must be >= 0");
  std::vector<bool> drawn(outcomes.size(), false);
  int left = config.max_pictures;
  for (std::size_t i = 0; i < outcomes.size() && left > 0; ++i)
    if (pictured(outcomes[i])) {
      drawn[i] = true;
      --left;
    }

  pugi::xml_document doc;
  doc.append_child(pugi::node_doctype).set_value("html");
  pugi::xml_node html = add(doc, "html", {{"lang", "en"}});
  pugi::xml_node head = add(html, "head");
  add(head, "meta", {{"charset", "utf-8"}});
  add_text(head, "title", config.title);
  add_text(head, "style", kStyle);
  pugi::xml_node body = add(html, "body");
  add_text(body, "h1", config.title);
  pugi::xml_node dl = add(body, "dl", {{"class", "details"}});
  for (const auto& [what, value] : config.details) {
    add_text(dl, "dt", what);
    add_text(dl, "dd", value);
  }
  add_text(dl, "dt", "success");
  add_text(dl, "dd",
           "within " + fixed(config.evaluation.success_xy, 3) + " m and " +
               fixed(config.evaluation.success_theta * kDeg, 1) + " deg of the truth");
  summary_section(body, summarize(outcomes));
  plots_section(body, outcomes, config.evaluation);
  segments_section(body, outcomes, drawn);
  cases_section(body, map, log, outcomes, drawn, config);
  add_text(body, "script", kScript);

  // HTML, not XML: no declaration, and no <x/> shorthand (an HTML parser reads <td/> as an
  // unclosed <td>); <meta> is the one void element written, and </meta> is ignored by parsers.
  std::ostringstream out;
  doc.save(out, "", pugi::format_raw | pugi::format_no_declaration | pugi::format_no_empty_element_tags,
           pugi::encoding_utf8);
  return out.str();
}

}  // namespace echoloc
