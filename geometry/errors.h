#pragma once
// Typed errors shared by every Echoloc library. Libraries throw, never print or exit; the CLI
// (cli/) turns any of these into a one-line message and a non-zero exit status.
#include <stdexcept>
#include <string>

namespace echoloc {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Malformed or unreadable input: a map, a log, a result read back. The message names the file
// and the problem ("map.json: feature 3: plane has zero length").
struct InputError : Error {
  using Error::Error;
};

// A configuration value outside its documented domain (negative tolerance, beta >= 360 deg ...).
struct ConfigError : Error {
  using Error::Error;
};

}  // namespace echoloc
