#pragma once
// The malformed-input corpus of tests/data/bad/ and the checks shared by the reader and CLI
// tests: its README table (file, where, problem) and the one-line "<source>: <where>: <problem>"
// form of every InputError.
#include <functional>
#include <initializer_list>
#include <ostream>
#include <string>
#include <vector>

namespace echoloc::testing {

inline const std::string kBadInputs = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data/bad";

struct BadInput {
  std::string file, where, problem;  // where is "-" for a top-level problem
};

// gtest and ctest print a row as its file name, not as its bytes.
inline void PrintTo(const BadInput& b, std::ostream* os) { *os << b.file; }

// The rows of tests/data/bad/README.md whose file starts with `prefix` ("" for all).
std::vector<BadInput> bad_inputs(const std::string& prefix = "");

// Test failures for every file of tests/data/bad/ starting with `prefix` without a row, and for
// every row whose file is missing or listed twice.
void expect_table_covers_every_file(const std::string& prefix = "");

// The message of the InputError `f` throws ("" and a test failure otherwise).
std::string input_error(const std::function<void()>& f);

// One line "<source>: <where>: <problem...>" ("<source>: <problem...>" when where is empty or
// "-", and then none of `index_words`, such as "frame ", appears).
void expect_message(const std::string& message, const std::string& source, const std::string& where,
                    const std::string& problem, std::initializer_list<const char*> index_words = {});

}  // namespace echoloc::testing
