// Reading a result (../FORMATS.md, "Result") back, with the strict JSON reading and one-line
// messages of the map and log readers (maps/json_support.h).
#include <limits>
#include <map>
#include <utility>

#include "geometry/errors.h"
#include "maps/json_support.h"
#include "pipeline/result_json.h"

namespace echoloc {
namespace {

using json_support::describe;
using json_support::Fields;
using json_support::Json;
using json_support::key_name;

constexpr std::size_t kMaxBytes = 64u << 20;

// A non-negative integer that fits an int (3.0 and -1 are rejected, as are 2^40).
int count(const Fields& f, const Json& v, const char* key) {
  const bool integral = v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0);
  if (!integral) f.fail(key_name(key) + " must be a non-negative integer, got " + describe(v));
  const auto u = v.get<std::uint64_t>();
  if (u > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    f.fail(key_name(key) + " " + v.dump() + " is too large");
  return static_cast<int>(u);
}

int required_count(const Fields& f, const char* key) {
  const Json* v = f.get(key);
  if (!v) f.fail(key_name(key) + " is missing");
  return count(f, *v, key);
}

int optional_count(const Fields& f, const char* key, int fallback) {
  const Json* v = f.get(key);
  return v ? count(f, *v, key) : fallback;
}

double non_negative(const Fields& f, const char* key, double fallback) {
  const double v = f.number_or(key, fallback);
  if (v < 0.0) f.fail(key_name(key) + " must be >= 0, got " + json_support::number_text(v));
  return v;
}

const Json* array_or_null(const Fields& f, const char* key, bool required) {
  const Json* v = f.get(key);
  if (!v && required) f.fail(key_name(key) + " is missing");
  if (v && !v->is_array()) f.fail(key_name(key) + " must be an array, got " + describe(*v));
  return v;
}

MatchRecord parse_match(const Json& j, const std::string& source, const std::string& where) {
  const Fields f(j, source, where);
  MatchRecord m;
  m.feature = required_count(f, "feature");
  m.residual = f.number_or("residual", 0.0);
  if (f.get("local_feature")) {
    m.local_feature = required_count(f, "local_feature");
  } else {
    if (!f.get("frame") || !f.get("sensor"))
      f.fail("a matched return needs \"frame\" and \"sensor\" (or \"local_feature\")");
    m.frame = required_count(f, "frame");
    m.sensor = required_count(f, "sensor");
  }
  return m;
}

SolutionRecord parse_solution(const Json& j, const std::string& source, std::size_t index) {
  const std::string where = "solution " + std::to_string(index);
  const Fields f(j, source, where);
  SolutionRecord s;
  s.pose = {f.number("x"), f.number("y"), f.number("theta")};
  s.rms = non_negative(f, "rms", 0.0);
  s.cluster_size = optional_count(f, "cluster_size", 1);
  if (const Json* matched = array_or_null(f, "matched", false)) {
    for (std::size_t k = 0; k < matched->size(); ++k)
      s.matched.push_back(parse_match((*matched)[k], source, where + ": matched " + std::to_string(k)));
  }
  s.matches = optional_count(f, "matches", static_cast<int>(s.matched.size()));
  return s;
}

}  // namespace

ResultRecord parse_result(std::string_view text, const std::string& source) {
  const Json root = json_support::parse(text, source, kMaxBytes, {{"solutions", "solution"}});
  if (!root.is_object()) json_support::fail(source, "", "top level must be a JSON object, got " + describe(root));
  const Fields top(root, source, "");
  ResultRecord r;
  if (top.get("first") || top.get("last")) {
    r.first = required_count(top, "first");
    r.last = required_count(top, "last");
    if (r.first > r.last)
      top.fail("\"first\" " + std::to_string(r.first) + " comes after \"last\" " + std::to_string(r.last));
  }
  const Json* solutions = array_or_null(top, "solutions", true);
  for (std::size_t k = 0; k < solutions->size(); ++k) r.solutions.push_back(parse_solution((*solutions)[k], source, k));
  r.elapsed_ms = non_negative(top, "elapsed_ms", 0.0);
  if (const Json* complete = top.get("complete")) {
    if (!complete->is_boolean()) top.fail("\"complete\" must be true or false, got " + describe(*complete));
    r.complete = complete->get<bool>();
  }
  return r;
}

ResultRecord read_result(const std::string& path) {
  return parse_result(json_support::read_file(path, kMaxBytes), path);
}

RelocationResult to_relocation_result(const ResultRecord& record, const FeatureMap& map,
                                      std::span<const Observation> observations, const std::string& source) {
  std::map<std::pair<int, int>, int> index;  // (frame, sensor) -> observation
  for (std::size_t i = 0; i < observations.size(); ++i)
    index.emplace(std::pair{observations[i].frame, observations[i].sensor_index}, static_cast<int>(i));
  RelocationResult out;
  out.complete = record.complete;
  for (std::size_t k = 0; k < record.solutions.size(); ++k) {
    const SolutionRecord& s = record.solutions[k];
    Solution solution{s.pose, s.matches, s.rms, s.cluster_size, {}};
    for (std::size_t i = 0; i < s.matched.size(); ++i) {
      const MatchRecord& m = s.matched[i];
      const std::string where = "solution " + std::to_string(k) + ": matched " + std::to_string(i);
      if (m.feature >= static_cast<int>(map.features.size()))
        json_support::fail(source, where,
                           "feature " + std::to_string(m.feature) + " is not in the map (" +
                               std::to_string(map.features.size()) + " features)");
      if (m.local_feature >= 0 || observations.empty()) continue;
      const auto it = index.find({m.frame, m.sensor});
      if (it == index.end())
        json_support::fail(source, where,
                           "frame " + std::to_string(m.frame) + " sensor " + std::to_string(m.sensor) +
                               " is not a return of the log's frames used");
      solution.assignment.push_back({it->second, m.feature, m.residual});
    }
    out.solutions.push_back(std::move(solution));
  }
  return out;
}

}  // namespace echoloc
