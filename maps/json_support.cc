#include "maps/json_support.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <utility>

#include "geometry/errors.h"

namespace echoloc::json_support {
namespace {

// Escapes control characters (and DEL) so that `s` fits on one line.
std::string one_line(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

std::string display_name(const std::string& path) { return path.empty() ? "(empty path)" : path; }

// The DOM builder behind parse(): nlohmann's own parser is iterative, and this handler refuses
// containers nested deeper than kMaxDepth, so no input can exhaust the stack. (nlohmann's
// parser-callback DOM builder would do for the depth limit, but it rescans the parent container
// after every object, which is quadratic in the number of frames of a log.)
class Builder final : public nlohmann::json_sax<Json> {
 public:
  explicit Builder(std::initializer_list<Section> sections) : sections_(sections) {}

  Json root;
  bool too_deep = false;
  std::optional<std::string> duplicate_key;
  struct Problem {
    std::string kind, detail;
  };
  std::optional<std::pair<std::size_t, Problem>> error;  // byte position, problem

  // Where the parser stopped, as "feature 3", or "" outside the named sections.
  std::string where() const {
    if (section_ < 0 || !inside_) return "";
    const long index = open_ ? count_ - 1 : count_;
    return std::string(sections_.begin()[section_].label) + " " + std::to_string(index);
  }

  bool null() override { return add(nullptr); }
  bool boolean(bool v) override { return add(v); }
  bool number_integer(number_integer_t v) override { return add(v); }
  bool number_unsigned(number_unsigned_t v) override { return add(v); }
  bool number_float(number_float_t v, const string_t&) override { return add(v); }
  bool string(string_t& v) override { return add(std::move(v)); }
  bool binary(binary_t& v) override { return add(Json::binary(static_cast<binary_t::container_type&&>(v))); }

  bool start_object(std::size_t) override { return open(Json::value_t::object); }
  bool start_array(std::size_t) override { return open(Json::value_t::array); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    if (stack_.back()->contains(k)) {  // {"r": 1, "r": -1}: which one was meant?
      duplicate_key = k;
      return false;
    }
    if (stack_.size() == 1) {  // a key of the top-level object
      section_ = -1;
      inside_ = false;
      for (std::size_t i = 0; i < sections_.size(); ++i) {
        if (sections_.begin()[i].key == k) section_ = static_cast<int>(i);
      }
    }
    pending_ = &(*stack_.back())[k];
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
    std::string what = ex.what();
    Problem problem;
    if (ex.id == 406) {  // nlohmann::out_of_range: a number too large for a double
      problem.kind = "number out of range";
      const auto q = what.find('\'');
      if (q != std::string::npos) problem.detail = what.substr(q);
    } else {
      // "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error while
      // parsing value - invalid literal; last read: 'tru'" -> "invalid literal"
      problem.kind = "syntax error";
      const auto dash = what.find(" - ");
      if (dash != std::string::npos) {
        problem.detail = what.substr(dash + 3);
        const auto last_read = problem.detail.find("; last read:");
        if (last_read != std::string::npos) problem.detail.erase(last_read);
      }
    }
    if (problem.detail.size() > 120) problem.detail = problem.detail.substr(0, 117) + "...";
    error.emplace(position, std::move(problem));
    return false;
  }

 private:
  template <class V>
  Json* place(V&& v) {
    if (stack_.empty()) {
      root = Json(std::forward<V>(v));
      return &root;
    }
    Json* top = stack_.back();
    if (top->is_array()) {
      top->emplace_back(std::forward<V>(v));
      return &top->back();
    }
    *pending_ = Json(std::forward<V>(v));
    return pending_;
  }

  template <class V>
  bool add(V&& v) {
    if (inside_ && stack_.size() == 2) {  // a scalar element of a named section
      ++count_;
      open_ = false;
    }
    place(std::forward<V>(v));
    return true;
  }

  bool open(Json::value_t type) {
    const std::size_t depth = stack_.size();  // containers around this one
    if (depth == 1 && section_ >= 0 && stack_.back()->is_object()) {
      inside_ = type == Json::value_t::array;
      count_ = 0;
      open_ = false;
    } else if (depth == 2 && inside_) {
      ++count_;
      open_ = true;
    }
    if (depth >= static_cast<std::size_t>(kMaxDepth)) {
      too_deep = true;
      return false;
    }
    stack_.push_back(place(type));
    return true;
  }

  bool close() {
    stack_.pop_back();
    if (stack_.size() == 2 && inside_) {
      open_ = false;
    } else if (stack_.size() == 1 && inside_) {
      inside_ = false;  // the section's array is closed
      section_ = -1;
    }
    return true;
  }

  std::initializer_list<Section> sections_;
  std::vector<Json*> stack_;
  Json* pending_ = nullptr;
  int section_ = -1;     // the section of the current top-level key
  bool inside_ = false;  // inside that section's array
  long count_ = 0;       // elements of the section started so far
  bool open_ = false;    // the last element is a container still open
};

}  // namespace

void fail(const std::string& source, const std::string& where, const std::string& problem) {
  std::string message = display_name(source) + ": ";
  if (!where.empty()) message += where + ": ";
  message += problem;
  throw InputError(one_line(message));
}

std::string read_file(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  const std::string limit = "larger than the limit of " + std::to_string(max_bytes) + " bytes";
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!ec && fs::is_directory(status)) fail(path, "", "cannot read: is a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int e = errno;
    fail(path, "", std::string("cannot open: ") + (e ? std::strerror(e) : "unknown error"));
  }
  if (!ec && fs::is_regular_file(status)) {
    const auto size = fs::file_size(path, ec);
    if (!ec && size > max_bytes) fail(path, "", "file is " + std::to_string(size) + " bytes, " + limit);
  }
  // Also bounded for files whose size is unknown in advance (pipes) or grows while read.
  std::string text;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > max_bytes) fail(path, "", "file is " + limit);
    text.append(buffer, got);
  }
  if (in.bad()) fail(path, "", "read error");
  return text;
}

void write_file(const std::string& path, const std::string& text) {
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (out) out.close();
  if (!out) {
    const int e = errno;
    throw Error(one_line(display_name(path) + ": cannot write: " + (e ? std::strerror(e) : "output error")));
  }
}

Json parse(std::string_view text, const std::string& source, std::size_t max_bytes,
           std::initializer_list<Section> sections) {
  if (text.size() > max_bytes) {
    fail(source, "",
         "input is " + std::to_string(text.size()) + " bytes, larger than the limit of " + std::to_string(max_bytes) +
             " bytes");
  }
  Builder builder(sections);
  const bool ok = Json::sax_parse(text.begin(), text.end(), &builder);
  if (builder.too_deep) {
    fail(source, builder.where(), "JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
  }
  if (builder.duplicate_key) {
    fail(source, builder.where(), "duplicate key " + quote(*builder.duplicate_key) + " in one object");
  }
  if (!ok || builder.error) {
    const std::size_t byte = builder.error ? builder.error->first : 0;
    const Builder::Problem problem = builder.error ? builder.error->second : Builder::Problem{"syntax error", ""};
    // nlohmann counts characters read (1-based); the offending one is byte - 1.
    const std::size_t at = std::min(byte == 0 ? 0 : byte - 1, text.size());
    const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
    const std::size_t nl = at == 0 ? std::string_view::npos : text.rfind('\n', at - 1);
    const std::size_t column = nl == std::string_view::npos ? at + 1 : at - nl;
    // nlohmann reads a NUL byte as the end of the input; say what is really there.
    const std::string detail =
        at < text.size() && text[at] == '\0' ? "a NUL byte (not allowed in JSON text)" : problem.detail;
    fail(source, builder.where(),
         "not JSON: " + problem.kind + " at byte " + std::to_string(byte) + " (line " + std::to_string(line) +
             ", column " + std::to_string(column) + ")" + (detail.empty() ? "" : ": " + detail));
  }
  return std::move(builder.root);
}

void check_format(const Json& root, const std::string& source, std::string_view expected) {
  const auto it = root.find("format");
  const std::string wanted = "(expected " + std::string(expected) + ")";
  if (it == root.end()) fail(source, "", "\"format\" is missing " + wanted);
  if (!it->is_string()) fail(source, "", "\"format\" must be a string " + wanted + ", got " + describe(*it));
  const auto& format = it->get_ref<const std::string&>();
  if (format != expected) fail(source, "", "format " + quote(format) + " is not supported " + wanted);
}

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // Shortest round-trip digits; plain notation for everyday magnitudes ("2000000", "0.15").
  const double a = std::abs(v);
  const bool plain = a == 0.0 || (a >= 1e-4 && a < 1e15);
  char buffer[64];
  const auto result = plain ? std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed)
                            : std::to_chars(buffer, buffer + sizeof buffer, v);
  std::string s(buffer, result.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string quote(std::string_view s) {
  constexpr std::size_t kMax = 60;
  std::string out = "'" + one_line(s.substr(0, kMax)) + "'";
  if (s.size() > kMax) out += "...";
  return out;
}

std::string key_name(std::string_view key) {
  std::string out;
  out.reserve(key.size() + 2);
  out.append(1, '"').append(key).append(1, '"');
  return out;
}

std::string describe(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return v.get<bool>() ? "true" : "false";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
      return v.dump();
    case Json::value_t::number_float:
      return number_text(v.get<double>());
    case Json::value_t::string:
      return "string " + quote(v.get_ref<const std::string&>());
    case Json::value_t::array:
      return "an array of " + std::to_string(v.size()) + (v.size() == 1 ? " element" : " elements");
    case Json::value_t::object:
      return "an object";
    default:
      return v.type_name();
  }
}

Fields::Fields(const Json& obj, const std::string& source, std::string where)
    : obj_(obj), source_(source), where_(std::move(where)) {
  if (!obj_.is_object()) fail("expected an object, got " + describe(obj_));
}

const Json* Fields::get(const char* key) const {
  const auto it = obj_.find(key);
  return it == obj_.end() ? nullptr : &*it;
}

void Fields::fail(const std::string& problem) const { json_support::fail(source_, where_, problem); }

double Fields::finite(const Json& v, const std::string& name) const {
  if (!v.is_number()) {
    fail(name + " must be a finite number, got " + describe(v) +
         (v.is_null() ? " (NaN and infinity are not allowed)" : ""));
  }
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(name + " is not finite");
  return d;
}

double Fields::number(const char* key) const {
  const Json* v = get(key);
  if (!v) fail(key_name(key) + " is missing");
  return finite(*v, json_support::key_name(key));
}

double Fields::number_or(const char* key, double fallback) const {
  const Json* v = get(key);
  return v ? finite(*v, json_support::key_name(key)) : fallback;
}

std::vector<double> Fields::numbers(const char* key, std::size_t n) const {
  const std::string name = json_support::key_name(key);
  const Json* v = get(key);
  if (!v) fail(name + " is missing");
  if (!v->is_array() || v->size() != n) {
    fail(name + " must be an array of " + std::to_string(n) + " numbers, got " + describe(*v));
  }
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(finite((*v)[i], name + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace echoloc::json_support
