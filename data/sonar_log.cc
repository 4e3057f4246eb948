#include "data/sonar_log.h"

#include <cmath>

#include "geometry/errors.h"
#include "maps/json_support.h"

namespace echoloc {
namespace {

using json_support::describe;
using json_support::fail;
using json_support::Fields;
using json_support::Json;
using json_support::number_text;
using json_support::OrderedJson;

constexpr const char* kFormat = "echoloc-log/1";

// Rejects an absurd coordinate (1e300 would overflow to infinity in pose arithmetic).
double coordinate(const Fields& f, double v, const std::string& name, const LogLimits& limits) {
  if (std::abs(v) > limits.max_coordinate) {
    f.fail(name + " = " + number_text(v) + " exceeds the coordinate limit of " + number_text(limits.max_coordinate));
  }
  return v;
}

Pose2 pose(const Fields& f, const char* key, const LogLimits& limits) {
  const std::vector<double> v = f.numbers(key, 3);
  const std::string name = json_support::key_name(key);
  return {coordinate(f, v[0], name + "[0]", limits), coordinate(f, v[1], name + "[1]", limits), v[2]};
}

// A required, non-empty array of at most `limit` elements under `key` of the top level.
const Json& section(const Fields& top, const char* key, const char* what, std::size_t limit) {
  const std::string name = json_support::key_name(key);
  const Json* v = top.get(key);
  if (!v) top.fail(name + " is missing");
  if (!v->is_array()) top.fail(name + " must be an array, got " + describe(*v));
  if (v->empty()) top.fail(name + " is empty: a log needs at least one " + what);
  if (v->size() > limit) {
    top.fail(name + " has " + std::to_string(v->size()) + " entries, more than the limit of " + std::to_string(limit));
  }
  return *v;
}

Frame parse_frame(const Json& j, const std::string& source, std::size_t index, const SonarLog& log, double previous_t,
                  const LogLimits& limits) {
  const Fields f(j, source, "frame " + std::to_string(index));
  Frame frame;
  frame.t = f.number("t");
  if (index > 0 && frame.t < previous_t) {
    f.fail("t = " + number_text(frame.t) + " is before frame " + std::to_string(index - 1) +
           "'s t = " + number_text(previous_t) + " (frames out of time order)");
  }
  frame.odom = pose(f, "odom", limits);

  const Json* ranges = f.get("ranges");
  if (!ranges) f.fail("\"ranges\" is missing");
  if (!ranges->is_array()) f.fail("\"ranges\" must be an array, got " + describe(*ranges));
  if (ranges->size() != log.sensors.size()) {
    f.fail("ranges has " + std::to_string(ranges->size()) + (ranges->size() == 1 ? " entry" : " entries") +
           ", expected " + std::to_string(log.sensors.size()) + " (one per sensor)");
  }
  frame.ranges.reserve(ranges->size());
  for (std::size_t i = 0; i < ranges->size(); ++i) {
    const Json& r = (*ranges)[i];
    const std::string name = "ranges[" + std::to_string(i) + "]";
    const std::string sensor = " (sensor " + std::to_string(i) + ")";
    if (r.is_null()) {
      frame.ranges.emplace_back(std::nullopt);
      continue;
    }
    if (!r.is_number()) f.fail(name + " must be a number or null, got " + describe(r) + sensor);
    const double v = r.get<double>();
    if (!std::isfinite(v)) f.fail(name + " is not finite" + sensor);
    if (v < 0.0) f.fail(name + " = " + number_text(v) + " is negative" + sensor);
    if (v > log.max_range) {
      f.fail(name + " = " + number_text(v) + " exceeds max_range " + number_text(log.max_range) + sensor);
    }
    frame.ranges.emplace_back(v);
  }

  // "truth" is optional; null is taken as absent (a writer's way to say "unknown").
  if (const Json* truth = f.get("truth"); truth && !truth->is_null()) frame.truth = pose(f, "truth", limits);
  return frame;
}

OrderedJson xyt(const Pose2& p) { return OrderedJson::array({p.x, p.y, p.theta}); }

std::string dump(const OrderedJson& j) { return j.dump(-1, ' ', false, OrderedJson::error_handler_t::replace); }

}  // namespace

SonarLog parse_log(std::string_view text, const std::string& source, const LogLimits& limits) {
  const Json root = json_support::parse(text, source, limits.max_bytes, {{"sensors", "sensor"}, {"frames", "frame"}});
  if (!root.is_object()) fail(source, "", "top level must be a JSON object, got " + describe(root));
  json_support::check_format(root, source, kFormat);
  const Fields top(root, source, "");

  SonarLog log;
  const Json& sensors = section(top, "sensors", "sensor", limits.max_sensors);
  log.sensors.reserve(sensors.size());
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const Fields s(sensors[i], source, "sensor " + std::to_string(i));
    log.sensors.push_back({coordinate(s, s.number("x"), "\"x\"", limits), coordinate(s, s.number("y"), "\"y\"", limits),
                           s.number("theta")});
  }

  log.min_range = top.number_or("min_range", 0.0);
  if (log.min_range < 0.0) top.fail("\"min_range\" = " + number_text(log.min_range) + " is negative");
  log.max_range = top.number("max_range");
  if (!(log.max_range > log.min_range)) {
    top.fail("\"max_range\" = " + number_text(log.max_range) +
             " must be greater than \"min_range\" = " + number_text(log.min_range));
  }
  if (log.max_range > limits.max_range_limit) {
    top.fail("\"max_range\" = " + number_text(log.max_range) + " exceeds the limit of " +
             number_text(limits.max_range_limit) + " m");
  }

  const Json& frames = section(top, "frames", "frame", limits.max_frames);
  log.frames.reserve(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double previous_t = k > 0 ? log.frames.back().t : 0.0;
    log.frames.push_back(parse_frame(frames[k], source, k, log, previous_t, limits));
  }
  return log;
}

SonarLog read_log(const std::string& path, const LogLimits& limits) {
  return parse_log(json_support::read_file(path, limits.max_bytes), path, limits);
}

std::string to_json(const SonarLog& log) {
  std::string out = "{\n  \"format\": \"" + std::string(kFormat) + "\",\n  \"sensors\": [";
  for (std::size_t i = 0; i < log.sensors.size(); ++i) {
    const Pose2& s = log.sensors[i];
    OrderedJson j;
    j["x"] = s.x;
    j["y"] = s.y;
    j["theta"] = s.theta;
    out += (i == 0 ? "\n    " : ",\n    ") + dump(j);
  }
  out += "\n  ],\n  \"min_range\": " + dump(log.min_range) + ",\n  \"max_range\": " + dump(log.max_range) +
         ",\n  \"frames\": [";
  for (std::size_t k = 0; k < log.frames.size(); ++k) {
    const Frame& frame = log.frames[k];
    OrderedJson j;
    j["t"] = frame.t;
    j["odom"] = xyt(frame.odom);
    OrderedJson ranges = OrderedJson::array();
    for (const auto& r : frame.ranges) {
      if (r) {
        ranges.push_back(*r);
      } else {
        ranges.push_back(nullptr);
      }
    }
    j["ranges"] = std::move(ranges);
    if (frame.truth) j["truth"] = xyt(*frame.truth);
    out += (k == 0 ? "\n    " : ",\n    ") + dump(j);
  }
  out += "\n  ]\n}\n";
  return out;
}

void write_log(const SonarLog& log, const std::string& path) { json_support::write_file(path, to_json(log)); }

}  // namespace echoloc
