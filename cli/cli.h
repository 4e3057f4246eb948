#pragma once
// The echoloc command line (../FORMATS.md): the only code that knows argv, files and streams.
#include <iosfwd>

namespace echoloc {

// Runs `echoloc <subcommand> ...`. Every failure is one line on `err` and a non-zero status:
// 1 for bad input or a failed run, 2 for a bad command line.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace echoloc
