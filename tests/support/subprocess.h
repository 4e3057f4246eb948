#pragma once
// Runs a program as a child process for end-to-end tests: posix_spawn (no shell), stdin from
// /dev/null, stdout and stderr captured through files, killed after a timeout, and its exit
// status, wall time and peak memory (max RSS, from wait4) reported.
#include <chrono>
#include <ostream>
#include <string>
#include <vector>

namespace echoloc::testing {

struct ProcessOutcome {
  bool timed_out = false;
  bool exited = false;   // normal exit (not a signal)
  int code = -1;         // exit status if exited
  int signal = 0;        // terminating signal otherwise
  std::string out, err;  // out is empty when stdout went to a file
  long max_rss_kb = 0;   // the child's peak resident memory
  double wall_ms = 0.0;
  std::string command;  // for messages
};

std::ostream& operator<<(std::ostream& os, const ProcessOutcome& r);

// Runs `program args...`; stdout goes to `stdout_path` if given, else it is captured.
ProcessOutcome run_process(const std::string& program, const std::vector<std::string>& args,
                           std::chrono::milliseconds timeout, const std::string& stdout_path = "");

// Test failures unless r is a failure as FORMATS.md requires it: exit status `code`, nothing on
// stdout, one line on stderr that contains `mentions`.
void expect_failure(const ProcessOutcome& r, int code, const std::string& mentions);

}  // namespace echoloc::testing
