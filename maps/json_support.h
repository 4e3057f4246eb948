#pragma once
// Internal to maps/ and data/ (not a public API): the strict JSON reading shared by the
// echoloc-map/1 and echoloc-log/1 readers. Size and nesting limits, and InputError messages of
// exactly one line: "<source>: <where>: <problem>" (where may be empty).
#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace echoloc::json_support {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// Containers nested deeper than this are rejected (the top-level object is level 1).
inline constexpr int kMaxDepth = 64;

// A top-level key whose array elements are named in parse errors: with {"features", "feature"},
// a syntax error inside the fourth element of "features" reads "<source>: feature 3: ...".
struct Section {
  std::string_view key;
  std::string_view label;
};

// Throws InputError("<source>: <where>: <problem>"); control characters are escaped so the
// message is always one line.
[[noreturn]] void fail(const std::string& source, const std::string& where, const std::string& problem);

// The whole file; rejects a file larger than max_bytes (before reading it when its size is
// known), a directory, or one that cannot be opened or read.
std::string read_file(const std::string& path, std::size_t max_bytes);

// Writes text to path; throws Error("<path>: cannot write: ...") on failure.
void write_file(const std::string& path, const std::string& text);

// Strict JSON (no comments, no trailing content, no key twice in one object) with the size and
// depth limits.
Json parse(std::string_view text, const std::string& source, std::size_t max_bytes,
           std::initializer_list<Section> sections);

// The top-level "format" must be `expected`.
void check_format(const Json& root, const std::string& source, std::string_view expected);

// For messages: shortest round-trip text of a number ("0.1", "2e+06", "3.0").
std::string number_text(double v);
// For messages: a string in single quotes, escaped and truncated to a readable length.
std::string quote(std::string_view s);
// For messages: a key in double quotes ("\"max_range\"").
std::string key_name(std::string_view key);
// For messages: a JSON value in a few words ("null", "'abc'", "an array of 3 elements").
std::string describe(const Json& v);

// Reads the fields of one JSON object (a feature, a sensor, a frame, the top level) with
// errors naming `where`.
class Fields {
 public:
  // Fails unless `obj` is an object.
  Fields(const Json& obj, const std::string& source, std::string where);

  const Json* get(const char* key) const;  // nullptr when absent
  // A required finite number.
  double number(const char* key) const;
  // An optional finite number.
  double number_or(const char* key, double fallback) const;
  // A required array of exactly n finite numbers.
  std::vector<double> numbers(const char* key, std::size_t n) const;
  // Checks a value found under `name` ("\"a\"[1]", "ranges[3]") is a finite number.
  double finite(const Json& v, const std::string& name) const;

  [[noreturn]] void fail(const std::string& problem) const;
  const std::string& source() const { return source_; }
  const std::string& where() const { return where_; }

 private:
  const Json& obj_;
  const std::string& source_;
  std::string where_;
};

}  // namespace echoloc::json_support
