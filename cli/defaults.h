#pragma once
// Option defaults as a person writes them: program_options prints a default through a stream at
// 17 significant digits (0.10000000000000001); `defaulted` gives it the shortest text that reads
// back to the same value (std::to_chars), so --help shows 0.1. Internal to cli/.
#include <charconv>
#include <string>
#include <type_traits>

#include <boost/program_options.hpp>

namespace echoloc {

// The shortest text that parses back to `v` (numbers), "true"/"false" (bools), `v` (strings).
template <class T>
std::string shortest(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_arithmetic_v<T>) {
    char buffer[64];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    return ec == std::errc() ? std::string(buffer, end) : std::string();
  } else {
    return std::string(v);
  }
}

// po::value(field) with the field's current value as the default, shown by `shortest`.
template <class T>
boost::program_options::typed_value<T>* defaulted(T* field) {
  return boost::program_options::value(field)->default_value(*field, shortest(*field));
}

// po::value<T>() with the default `v`, shown by `shortest`.
template <class T>
boost::program_options::typed_value<T>* defaulted(const T& v) {
  return boost::program_options::value<T>()->default_value(v, shortest(v));
}

}  // namespace echoloc
