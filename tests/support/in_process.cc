#include "support/in_process.h"

#include <sstream>

#include "cli/cli.h"

namespace echoloc::testing {

CliRun run_in_process(std::vector<std::string> args) {
  args.insert(args.begin(), "echoloc");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

}  // namespace echoloc::testing
