#pragma once
// Checks shared by the fuzz targets: a failed check aborts, which libFuzzer reports as a crash
// with the input that caused it.
#include <cstdio>
#include <cstdlib>
#include <string_view>

#define FUZZ_CHECK(condition)                                                            \
  do {                                                                                   \
    if (!(condition)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)

namespace echoloc::fuzz {

// An InputError message is one line starting with the source's name.
inline void check_one_line(std::string_view message, std::string_view prefix) {
  FUZZ_CHECK(message.substr(0, prefix.size()) == prefix);
  FUZZ_CHECK(message.find('\n') == std::string_view::npos);
  FUZZ_CHECK(message.find('\r') == std::string_view::npos);
}

}  // namespace echoloc::fuzz
