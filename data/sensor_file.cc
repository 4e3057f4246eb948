#include "data/sensor_file.h"

#include <cmath>
#include <numbers>

#include "geometry/errors.h"
#include "maps/json_support.h"

namespace echoloc {
namespace {

using json_support::describe;
using json_support::Fields;
using json_support::Json;
using json_support::number_text;
using json_support::OrderedJson;

constexpr const char* kFormat = "echoloc-sensor/1";
constexpr std::size_t kMaxBytes = 1u << 20;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr TargetType kTypes[] = {TargetType::Plane, TargetType::Corner, TargetType::Edge, TargetType::Cylinder};

void only_keys(const Json& obj, const Fields& f, std::initializer_list<const char*> keys) {
  for (const auto& [key, value] : obj.items()) {
    bool known = false;
    for (const char* k : keys) known = known || key == k;
    if (!known) f.fail("unknown key " + json_support::key_name(key));
  }
}

double in_range(const Fields& f, const char* key, double lo, double hi, bool open_lo, bool open_hi,
                const std::string& domain) {
  const double v = f.number(key);
  if ((open_lo ? v <= lo : v < lo) || (open_hi ? v >= hi : v > hi))
    f.fail(json_support::key_name(key) + " = " + number_text(v) + " must be " + domain);
  return v;
}

}  // namespace

SensorModel parse_sensor_model(std::string_view text, const std::string& source, SensorFileInfo* info) {
  const Json root = json_support::parse(text, source, kMaxBytes, {});
  if (!root.is_object()) json_support::fail(source, "", "top level must be a JSON object, got " + describe(root));
  json_support::check_format(root, source, kFormat);
  const Fields top(root, source, "");
  only_keys(root, top, {"format", "types", "sigma0", "sigma_per_metre", "outlier_rate", "source"});
  SensorModel m;
  SensorFileInfo got;
  m.sigma0 = in_range(top, "sigma0", 0.0, 10.0, true, false, "a positive number of metres (at most 10)");
  m.sigma_per_metre = in_range(top, "sigma_per_metre", 0.0, 1.0, false, true, "zero or more, below 1");
  m.outlier_rate = in_range(top, "outlier_rate", 0.0, 1.0, false, true, "in [0, 1)");
  if (const Json* s = top.get("source")) {
    if (!s->is_string()) top.fail("\"source\" must be a string, got " + describe(*s));
    got.source = s->get<std::string>();
  }
  const Json* types = top.get("types");
  if (!types) top.fail("\"types\" is missing");
  const Fields by_type(*types, source, "types");
  only_keys(*types, by_type, {"plane", "corner", "edge", "cylinder"});
  for (TargetType t : kTypes) {
    const Json* entry = by_type.get(to_string(t));
    if (!entry) by_type.fail(json_support::key_name(to_string(t)) + " is missing");
    const Fields f(*entry, source, std::string("types.") + to_string(t));
    only_keys(*entry, f, {"cone_deg", "detection", "returns"});
    TypeResponse& r = m.response(t);
    r.cone = in_range(f, "cone_deg", 0.0, 180.0, true, true, "between 0 and 180 degrees") * kDeg;
    r.detection = in_range(f, "detection", 0.0, 1.0, false, false, "in [0, 1]");
    if (const Json* n = f.get("returns")) {
      if (!n->is_number_integer() || n->get<long long>() < -1)
        f.fail("\"returns\" must be an integer, -1 (not fitted) or more, got " + describe(*n));
      got.returns[static_cast<int>(t)] = n->get<long long>();
    }
  }
  if (info) *info = got;
  return m;
}

SensorModel read_sensor_model(const std::string& path, SensorFileInfo* info) {
  return parse_sensor_model(json_support::read_file(path, kMaxBytes), path, info);
}

std::string to_json(const SensorModel& m, const SensorFileInfo& info) {
  OrderedJson j;
  j["format"] = kFormat;
  if (!info.source.empty()) j["source"] = info.source;
  OrderedJson types = OrderedJson::object();
  for (TargetType t : kTypes) {
    const TypeResponse& r = m.response(t);
    types[to_string(t)] = {{"cone_deg", std::round(r.cone / kDeg * 1e6) / 1e6},  // a micro-degree: readable
                           {"detection", r.detection},
                           {"returns", info.returns[static_cast<int>(t)]}};
  }
  j["types"] = types;
  j["sigma0"] = m.sigma0;
  j["sigma_per_metre"] = m.sigma_per_metre;
  j["outlier_rate"] = m.outlier_rate;
  return j.dump(2) + "\n";
}

void write_sensor_model(const SensorModel& model, const std::string& path, const SensorFileInfo& info) {
  json_support::write_file(path, to_json(model, info));
}

}  // namespace echoloc
