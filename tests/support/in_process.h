#pragma once
// `echoloc args...` run inside the test process (cli/cli.h's run_cli), output captured:
// faster than a subprocess where the exit path itself is not under test.
#include <string>
#include <vector>

namespace echoloc::testing {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run_in_process(std::vector<std::string> args);

}  // namespace echoloc::testing
