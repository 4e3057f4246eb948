#pragma once
// Scratch files for tests: one directory per test process, made on first use and removed at
// exit. Its name has spaces, so that paths with spaces are exercised everywhere.
#include <filesystem>
#include <string>

namespace echoloc::testing {

// The directory, as "<tmp>/echoloc <what> XXXXXX" for the first `what` asked for.
const std::filesystem::path& scratch_dir(const std::string& what = "test");

// A path in that directory.
inline std::filesystem::path scratch_path(const std::string& name) { return scratch_dir() / name; }

}  // namespace echoloc::testing
