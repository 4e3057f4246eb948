#include "maps/feature_map.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <unordered_map>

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
using json_support::quote;

constexpr const char* kFormat = "echoloc-map/1";
constexpr double kMinPlaneLength = 1e-9;  // metres: a shorter plane has "zero length"
constexpr double kSameEndpoint = 1e-9;    // metres, per coordinate: duplicate-plane tolerance

Eigen::Vector2d point(const Fields& f, const char* key, const MapLimits& limits) {
  const std::vector<double> v = f.numbers(key, 2);
  for (int i = 0; i < 2; ++i) {
    if (std::abs(v[i]) > limits.max_coordinate) {
      f.fail(json_support::key_name(key) + "[" + std::to_string(i) + "] = " + number_text(v[i]) +
             " exceeds the coordinate limit of " + number_text(limits.max_coordinate));
    }
  }
  return {v[0], v[1]};
}

FeatureId parse_id(const Fields& f) {
  const Json* id = f.get("id");
  if (!id) return std::monostate{};
  if (id->is_string()) return id->get<std::string>();
  if (id->is_number_unsigned()) {
    const auto u = id->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      f.fail("\"id\" " + id->dump() + " is out of range (an integer id must fit in 64 bits)");
    }
    return static_cast<std::int64_t>(u);
  }
  if (id->is_number_integer()) return id->get<std::int64_t>();
  f.fail("\"id\" must be an integer or a string, got " + describe(*id));
}

Feature parse_feature(const Json& j, const std::string& source, std::size_t index, const MapLimits& limits) {
  const Fields f(j, source, "feature " + std::to_string(index));
  const Json* type = f.get("type");
  if (!type) f.fail("\"type\" is missing");
  if (!type->is_string()) f.fail("\"type\" must be a string, got " + describe(*type));
  const auto& name = type->get_ref<const std::string&>();

  Feature feature;
  Target& t = feature.target;
  if (name == "plane") {
    t.type = TargetType::Plane;
    t.a = point(f, "a", limits);
    t.b = point(f, "b", limits);
    if ((t.b - t.a).norm() < kMinPlaneLength) f.fail("plane has zero length");
    if (const Json* side = f.get("free_side")) {
      if (side->is_string() && side->get_ref<const std::string&>() == "left") {
        t.free_side = FreeSide::Left;
      } else if (side->is_string() && side->get_ref<const std::string&>() == "right") {
        t.free_side = FreeSide::Right;
      } else {
        f.fail("\"free_side\" must be \"left\" or \"right\" (omit it for both), got " + describe(*side));
      }
    }
  } else if (name == "corner" || name == "edge") {
    t.type = name == "corner" ? TargetType::Corner : TargetType::Edge;
    t.a = point(f, "p", limits);
  } else if (name == "cylinder") {
    t.type = TargetType::Cylinder;
    t.a = point(f, "c", limits);
    t.radius = f.number("r");
    if (!(t.radius > 0.0)) f.fail("cylinder radius \"r\" must be > 0, got " + number_text(t.radius));
    if (t.radius > limits.max_coordinate) {
      f.fail("cylinder radius \"r\" = " + number_text(t.radius) + " exceeds the coordinate limit of " +
             number_text(limits.max_coordinate));
    }
  } else {
    f.fail("unknown type " + quote(name) + " (expected plane, corner, edge or cylinder)");
  }
  feature.id = parse_id(f);
  return feature;
}

// Rejects two planes with the same endpoints (either order) within kSameEndpoint. Planes are
// hashed by the grid cells of their endpoints (cells much larger than the tolerance); a plane
// is looked up under every cell its tolerance box touches, so the check is linear in the map.
void check_duplicate_planes(const FeatureMap& map, const std::string& source) {
  // Much larger than the tolerance, and not a round number, so that the round coordinates of
  // real maps seldom lie within the tolerance of a cell boundary.
  constexpr double kCell = 1.234567e-6;
  using Cell = std::pair<std::int64_t, std::int64_t>;
  struct Key {
    Cell p, q;  // ordered: p <= q
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const std::int64_t v : {k.p.first, k.p.second, k.q.first, k.q.second}) {
        h = (h ^ static_cast<std::uint64_t>(v)) * 0x100000001b3ull;
        h ^= h >> 29;
      }
      return static_cast<std::size_t>(h);
    }
  };
  const auto cell = [](double x) { return static_cast<std::int64_t>(std::floor(x / kCell)); };
  const auto make_key = [](Cell a, Cell b) { return a <= b ? Key{a, b} : Key{b, a}; };
  // The cells within kSameEndpoint of p: one, or up to four near cell boundaries.
  struct Cells {
    std::array<Cell, 4> cell;
    int n = 0;
  };
  const auto touched = [&](const Eigen::Vector2d& p) {
    Cells out;
    for (std::int64_t x = cell(p.x() - kSameEndpoint); x <= cell(p.x() + kSameEndpoint); ++x) {
      for (std::int64_t y = cell(p.y() - kSameEndpoint); y <= cell(p.y() + kSameEndpoint); ++y) {
        out.cell[static_cast<std::size_t>(out.n++)] = {x, y};
      }
    }
    return out;
  };
  const auto near = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return std::abs(p.x() - q.x()) <= kSameEndpoint && std::abs(p.y() - q.y()) <= kSameEndpoint;
  };

  std::unordered_multimap<Key, std::size_t, Hash> seen;
  seen.reserve(map.features.size());
  for (std::size_t i = 0; i < map.features.size(); ++i) {
    const Target& t = map.features[i].target;
    if (t.type != TargetType::Plane) continue;
    const Cells ca = touched(t.a), cb = touched(t.b);
    for (int u = 0; u < ca.n; ++u) {
      for (int v = 0; v < cb.n; ++v) {
        const auto [first, last] =
            seen.equal_range(make_key(ca.cell[static_cast<std::size_t>(u)], cb.cell[static_cast<std::size_t>(v)]));
        for (auto it = first; it != last; ++it) {
          const Target& o = map.features[it->second].target;
          if ((near(t.a, o.a) && near(t.b, o.b)) || (near(t.a, o.b) && near(t.b, o.a))) {
            fail(source, "feature " + std::to_string(i),
                 "plane duplicates feature " + std::to_string(it->second) + " (same endpoints)");
          }
        }
      }
    }
    seen.emplace(make_key({cell(t.a.x()), cell(t.a.y())}, {cell(t.b.x()), cell(t.b.y())}), i);
  }
}

OrderedJson xy(const Eigen::Vector2d& p) { return OrderedJson::array({p.x(), p.y()}); }

// "free_space": {"origin": [x, y, theta], "cell": c, "size": [w, h], "runs": [[s, n], ...]}: the
// cells in row-major order from the bottom row up, as runs of n cells of state s (0 unknown,
// 1 free, 2 occupied).
Ground parse_free_space(const Json& j, const std::string& source, const MapLimits& limits) {
  const Fields f(j, source, "free_space");
  const std::vector<double> o = f.numbers("origin", 3);
  for (int i = 0; i < 2; ++i)
    if (std::abs(o[i]) > limits.max_coordinate)
      f.fail("\"origin\"[" + std::to_string(i) + "] = " + number_text(o[i]) + " exceeds the coordinate limit of " +
             number_text(limits.max_coordinate));
  const double cell = f.number("cell");
  if (!(cell > 0.0) || cell > limits.max_coordinate) f.fail("\"cell\" must be > 0, got " + number_text(cell));
  const std::vector<double> size = f.numbers("size", 2);
  for (const double v : size)
    if (!(v >= 1.0) || v != std::floor(v) || v > double(limits.max_ground_cells))
      f.fail("\"size\" must be two positive integers, got " + number_text(v));
  const auto width = static_cast<std::size_t>(size[0]), height = static_cast<std::size_t>(size[1]);
  if (width * height > limits.max_ground_cells)
    f.fail(std::to_string(width) + " x " + std::to_string(height) + " cells, more than the limit of " +
           std::to_string(limits.max_ground_cells));
  const Json* runs = f.get("runs");
  if (!runs) f.fail("\"runs\" is missing");
  if (!runs->is_array()) f.fail("\"runs\" must be an array, got " + describe(*runs));
  std::vector<GroundCell> cells;
  cells.reserve(width * height);
  for (std::size_t k = 0; k < runs->size(); ++k) {
    const Json& r = (*runs)[k];
    const std::string name = "\"runs\"[" + std::to_string(k) + "]";
    if (!r.is_array() || r.size() != 2 || !r[0].is_number_unsigned() || !r[1].is_number_unsigned() || r[0].get<std::uint64_t>() > 2)
      f.fail(name + " must be [state, count] (state 0 unknown, 1 free, 2 occupied; count >= 0), got " + describe(r));
    const auto n = r[1].get<std::uint64_t>();
    if (n > width * height - cells.size())
      f.fail("\"runs\" cover more than the " + std::to_string(width * height) + " cells of \"size\"");
    cells.insert(cells.end(), static_cast<std::size_t>(n), static_cast<GroundCell>(r[0].get<std::uint64_t>()));
  }
  if (cells.size() != width * height)
    f.fail("\"runs\" cover " + std::to_string(cells.size()) + " of the " + std::to_string(width * height) +
           " cells of \"size\"");
  return Ground(Pose2{o[0], o[1], o[2]}, cell, static_cast<int>(width), static_cast<int>(height), std::move(cells));
}

OrderedJson free_space_json(const Ground& g) {
  OrderedJson j;
  j["origin"] = OrderedJson::array({g.origin().x, g.origin().y, g.origin().theta});
  j["cell"] = g.cell();
  j["size"] = OrderedJson::array({g.width(), g.height()});
  OrderedJson runs = OrderedJson::array();
  std::uint64_t n = 0;
  GroundCell value = g.state(0, 0);
  for (int jj = 0; jj < g.height(); ++jj)
    for (int i = 0; i < g.width(); ++i) {
      if (g.state(i, jj) != value) {
        runs.push_back(OrderedJson::array({int(value), n}));
        n = 0;
        value = g.state(i, jj);
      }
      ++n;
    }
  runs.push_back(OrderedJson::array({int(value), n}));
  j["runs"] = std::move(runs);
  return j;
}

}  // namespace

FeatureMap parse_map(std::string_view text, const std::string& source, const MapLimits& limits) {
  const Json root = json_support::parse(text, source, limits.max_bytes, {{"features", "feature"}});
  if (!root.is_object()) fail(source, "", "top level must be a JSON object, got " + describe(root));
  json_support::check_format(root, source, kFormat);
  const Fields top(root, source, "");

  FeatureMap map;
  if (const Json* name = top.get("name")) {
    if (!name->is_string()) top.fail("\"name\" must be a string, got " + describe(*name));
    map.name = name->get<std::string>();
  }
  const Json* features = top.get("features");
  if (!features) top.fail("\"features\" is missing");
  if (!features->is_array()) top.fail("\"features\" must be an array, got " + describe(*features));
  if (features->empty()) top.fail("\"features\" is empty: a map needs at least one feature");
  if (features->size() > limits.max_features) {
    top.fail("\"features\" has " + std::to_string(features->size()) + " features, more than the limit of " +
             std::to_string(limits.max_features));
  }
  map.features.reserve(features->size());
  for (std::size_t i = 0; i < features->size(); ++i) {
    map.features.push_back(parse_feature((*features)[i], source, i, limits));
  }
  check_duplicate_planes(map, source);
  if (const Json* free_space = top.get("free_space")) map.free_space = parse_free_space(*free_space, source, limits);
  return map;
}

FeatureMap read_map(const std::string& path, const MapLimits& limits) {
  return parse_map(json_support::read_file(path, limits.max_bytes), path, limits);
}

std::string to_json(const FeatureMap& map) {
  const auto dump = [](const OrderedJson& j) { return j.dump(-1, ' ', false, OrderedJson::error_handler_t::replace); };
  std::string out = "{\n  \"format\": \"" + std::string(kFormat) + "\",\n";
  out += "  \"name\": " + dump(map.name) + ",\n";
  out += "  \"features\": [";
  for (std::size_t i = 0; i < map.features.size(); ++i) {
    const Feature& f = map.features[i];
    const Target& t = f.target;
    OrderedJson j;
    j["type"] = to_string(t.type);
    switch (t.type) {
      case TargetType::Plane:
        j["a"] = xy(t.a);
        j["b"] = xy(t.b);
        if (t.free_side != FreeSide::Both) j["free_side"] = t.free_side == FreeSide::Left ? "left" : "right";
        break;
      case TargetType::Corner:
      case TargetType::Edge:
        j["p"] = xy(t.a);
        break;
      case TargetType::Cylinder:
        j["c"] = xy(t.a);
        j["r"] = t.radius;
        break;
    }
    if (const auto* n = std::get_if<std::int64_t>(&f.id)) j["id"] = *n;
    if (const auto* s = std::get_if<std::string>(&f.id)) j["id"] = *s;
    out += (i == 0 ? "\n    " : ",\n    ") + dump(j);
  }
  out += "\n  ]";
  if (!map.free_space.empty()) out += ",\n  \"free_space\": " + dump(free_space_json(map.free_space));
  out += "\n}\n";
  return out;
}

void write_map(const FeatureMap& map, const std::string& path) { json_support::write_file(path, to_json(map)); }

FeatureMap moved(const FeatureMap& map, const Pose2& pose, double scale) {
  if (!pose.finite()) throw ConfigError("move: the pose must be finite");
  if (!(scale > 0.0) || !std::isfinite(scale)) throw ConfigError("move: the scale must be positive and finite");
  FeatureMap out{map.name, map.features, map.free_space.moved(pose, scale)};
  for (Feature& f : out.features) {
    Target& t = f.target;
    t.a = pose.transform(scale * t.a);
    if (t.type == TargetType::Plane) t.b = pose.transform(scale * t.b);
    t.radius *= scale;
  }
  return out;
}

Scene make_scene(const FeatureMap& map, double ground_margin) {
  std::vector<Target> targets;
  targets.reserve(map.features.size());
  for (const Feature& f : map.features) targets.push_back(f.target);
  return Scene(std::move(targets), map.free_space.grown(ground_margin));
}

}  // namespace echoloc
