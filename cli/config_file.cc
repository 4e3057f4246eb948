#include "cli/config_file.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <ostream>
#include <typeinfo>
#include <utility>

#include <boost/any.hpp>
#include <nlohmann/json.hpp>

#include "cli/defaults.h"
#include "cli/local_map_options.h"
#include "cli/mcl_options.h"
#include "cli/options.h"
#include "geometry/errors.h"
#include "maps/json_support.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

using Json = nlohmann::json;
using json_support::fail;
using json_support::key_name;

constexpr const char* kFormat = "echoloc-config/1";
constexpr std::size_t kMaxBytes = 1 << 20;  // a config file is a few kB

// Each section's options are bound to an object that lives as long as the program; they are
// only read for their names, types and defaults, never notified.
template <class Options>
po::options_description describe_static() {
  static Options options;
  return options.describe();
}

// The --config option: its value semantic carries the sections the command reads.
class ConfigValue : public po::typed_value<std::string> {
 public:
  explicit ConfigValue(std::vector<std::string> sections)
      : po::typed_value<std::string>(nullptr), sections_(std::move(sections)) {}
  const std::vector<std::string>& sections() const { return sections_; }

 private:
  std::vector<std::string> sections_;
};

const ConfigSection* find_section(const std::string& name) {
  for (const ConfigSection& s : config_sections())
    if (name == s.name) return &s;
  return nullptr;
}

std::string section_names() {
  std::string names;
  for (const ConfigSection& s : config_sections()) names += (names.empty() ? "" : ", ") + std::string(s.name);
  return names;
}

enum class Kind { Number, Integer, Unsigned, String, Boolean, Other };

Kind kind_of(const po::value_semantic& semantic) {
  const auto* typed = dynamic_cast<const po::typed_value_base*>(&semantic);
  if (!typed) return Kind::Other;
  const std::type_info& t = typed->value_type();
  if (t == typeid(double) || t == typeid(float)) return Kind::Number;
  if (t == typeid(int) || t == typeid(long) || t == typeid(long long)) return Kind::Integer;
  if (t == typeid(unsigned) || t == typeid(unsigned long) || t == typeid(unsigned long long)) return Kind::Unsigned;
  if (t == typeid(std::string)) return Kind::String;
  if (t == typeid(bool)) return Kind::Boolean;
  return Kind::Other;
}

// The command-line token for a JSON value of option `key`; fails (naming the file, section
// and key) when the value's type is not the option's.
std::string token(const Json& v, const po::option_description& option, const std::string& path,
                  const std::string& section) {
  const std::string& key = option.long_name();
  const auto wrong = [&](const char* expected) {
    fail(path, section, key_name(key) + " must be " + expected + ", got " + json_support::describe(v));
  };
  switch (kind_of(*option.semantic())) {
    case Kind::Number:
      if (!v.is_number()) wrong("a number");
      return shortest(v.get<double>());
    case Kind::Integer:
    case Kind::Unsigned:
      if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
      if (v.is_number_integer() && kind_of(*option.semantic()) == Kind::Integer)
        return std::to_string(v.get<std::int64_t>());
      wrong(kind_of(*option.semantic()) == Kind::Integer ? "an integer" : "a non-negative integer");
      break;
    case Kind::String:
      if (!v.is_string()) wrong("a string");
      return v.get<std::string>();
    case Kind::Boolean:
      if (!v.is_boolean()) wrong("true or false");
      return v.get<bool>() ? "true" : "false";
    case Kind::Other:
      if (v.is_string()) return v.get<std::string>();
      if (v.is_number()) return shortest(v.get<double>());
      if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
      wrong("a number, a string or true/false");
  }
  return {};
}

// The file, checked whole: its format, every section known and an object, every key an
// option of its section, every value of the option's type and accepted by it.
Json read_config(const std::string& path) {
  const Json root = json_support::parse(json_support::read_file(path, kMaxBytes), path, kMaxBytes, {});
  if (!root.is_object()) fail(path, "", "top level must be a JSON object");
  json_support::check_format(root, path, kFormat);
  for (const auto& [name, body] : root.items()) {
    if (name == "format") continue;
    const ConfigSection* section = find_section(name);
    if (!section) fail(path, "", "unknown section " + key_name(name) + " (expected " + section_names() + ")");
    if (!body.is_object()) fail(path, name, "must be an object of options, got " + json_support::describe(body));
    const po::options_description options = section->describe();
    for (const auto& [key, value] : body.items()) {
      const po::option_description* option = options.find_nothrow(key, false);
      if (!option) fail(path, name, "unknown key " + key_name(key) + " (see echoloc config --defaults)");
      if (value.is_null()) continue;  // not set: the built-in default
      const std::string text = token(value, *option, path, name);
      boost::any scratch;
      try {
        option->semantic()->parse(scratch, {text}, true);
      } catch (const po::error& e) {
        fail(path, name, key_name(key) + ": " + json_support::quote(text) + " is not a valid value");
      }
    }
  }
  return root;
}

// The default of `option` as JSON; null when it has none.
nlohmann::ordered_json default_json(const po::option_description& option) {
  boost::any value;
  if (!option.semantic()->apply_default(value)) return nullptr;
  if (const auto* d = boost::any_cast<double>(&value)) return *d;
  if (const auto* f = boost::any_cast<float>(&value)) return *f;
  if (const auto* i = boost::any_cast<int>(&value)) return *i;
  if (const auto* l = boost::any_cast<long>(&value)) return *l;
  if (const auto* u = boost::any_cast<unsigned>(&value)) return *u;
  if (const auto* ul = boost::any_cast<unsigned long>(&value)) return *ul;
  if (const auto* ull = boost::any_cast<unsigned long long>(&value)) return *ull;
  if (const auto* ll = boost::any_cast<long long>(&value)) return *ll;
  if (const auto* b = boost::any_cast<bool>(&value)) return *b;
  if (const auto* s = boost::any_cast<std::string>(&value)) return *s;
  return nullptr;
}

}  // namespace

const std::vector<ConfigSection>& config_sections() {
  static const std::vector<ConfigSection> sections{
      {"relocation", describe_static<RelocationOptions>},
      {"mcl", describe_static<MclOptions>},
      {"local-map", describe_static<LocalMapOptions>},
  };
  return sections;
}

po::options_description config_option(const std::vector<std::string>& sections) {
  std::string names;
  for (const std::string& s : sections) {
    if (!find_section(s)) throw std::logic_error("config_option: no section '" + s + "'");
    names += (names.empty() ? "" : ", ") + s;
  }
  auto* value = new ConfigValue(sections);
  value->value_name("F");
  po::options_description d("Config file");
  d.add_options()("config", value,
                  ("tuning values from an echoloc-config/1 file (sections " + names +
                   "; echoloc config --defaults prints one); options given here win")
                      .c_str());
  return d;
}

void apply_config_file(const po::options_description& desc, po::variables_map& vm) {
  if (!vm.count("config")) return;
  const po::option_description* config = desc.find_nothrow("config", false);
  const auto* value = config ? dynamic_cast<const ConfigValue*>(config->semantic().get()) : nullptr;
  if (!value) return;
  const std::string path = vm["config"].as<std::string>();
  const Json root = read_config(path);
  po::parsed_options parsed(&desc);
  for (const std::string& name : value->sections()) {
    const auto it = root.find(name);
    if (it == root.end()) continue;
    for (const auto& [key, v] : it->items()) {
      const po::option_description* option = desc.find_nothrow(key, false);
      if (!option || v.is_null()) continue;
      parsed.options.emplace_back(key, std::vector<std::string>{token(v, *option, path, name)});
    }
  }
  po::store(parsed, vm);  // the command line's values were stored first, so they stay
}

std::string default_config() {
  nlohmann::ordered_json root;
  root["format"] = kFormat;
  for (const ConfigSection& section : config_sections()) {
    nlohmann::ordered_json body = nlohmann::ordered_json::object();
    const po::options_description options = section.describe();
    for (const auto& option : options.options()) body[option->long_name()] = default_json(*option);
    root[section.name] = body;
  }
  return root.dump(2) + "\n";
}

int config_command(const std::vector<std::string>& args, Context& ctx) {
  po::options_description desc("echoloc config");
  desc.add_options()("defaults", po::bool_switch(), "print every tuning option at its default as a config file");
  po::variables_map vm;
  if (!parse("echoloc config --defaults", desc, args, vm, ctx)) return 0;
  if (!vm["defaults"].as<bool>()) throw UsageError("give --defaults (try echoloc config --help)");
  ctx.out << default_config();
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

}  // namespace echoloc
