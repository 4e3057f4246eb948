#include "support/subprocess.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>

#include "support/scratch.h"

extern char** environ;

namespace echoloc::testing {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Capture files, in this test process's scratch directory.
const fs::path& capture_dir() {
  static const fs::path dir = [] {
    fs::path d = scratch_dir("subprocess") / "captured";
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

}  // namespace

std::ostream& operator<<(std::ostream& os, const ProcessOutcome& r) {
  os << "command: " << r.command << "\n";
  if (r.timed_out) os << "TIMED OUT\n";
  if (r.exited)
    os << "exit status " << r.code << "\n";
  else
    os << "killed by signal " << r.signal << "\n";
  os << "wall " << r.wall_ms << " ms, max RSS " << r.max_rss_kb / 1024.0 << " MB\n";
  return os << "stdout (" << r.out.size() << " bytes): " << r.out.substr(0, 2000) << "\nstderr (" << r.err.size()
            << " bytes): " << r.err.substr(0, 2000) << "\n";
}

ProcessOutcome run_process(const std::string& program, const std::vector<std::string>& args,
                           std::chrono::milliseconds timeout, const std::string& stdout_path) {
  static int counter = 0;
  ++counter;
  const fs::path out_file = capture_dir() / ("stdout " + std::to_string(counter));
  const fs::path err_file = capture_dir() / ("stderr " + std::to_string(counter));
  ProcessOutcome r;
  r.command = "'" + program + "'";
  for (const std::string& a : args) r.command += " '" + a + "'";

  std::vector<std::string> storage{program};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  const std::string out_target = stdout_path.empty() ? out_file.string() : stdout_path;
  posix_spawn_file_actions_addopen(&actions, 1, out_target.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const auto started = std::chrono::steady_clock::now();
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    ADD_FAILURE() << "posix_spawn failed: " << std::strerror(rc) << " for " << r.command;
    return r;
  }

  const auto deadline = started + timeout;
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t w = ::wait4(pid, &status, WNOHANG, &usage);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {
      ADD_FAILURE() << "wait4 failed: " << std::strerror(errno);
      return r;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      r.timed_out = true;
      ::kill(pid, SIGKILL);
      while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  r.max_rss_kb = usage.ru_maxrss;
  r.exited = WIFEXITED(status);
  if (r.exited) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  if (stdout_path.empty()) r.out = slurp(out_file);
  r.err = slurp(err_file);
  std::error_code ec;
  fs::remove(out_file, ec);
  fs::remove(err_file, ec);
  return r;
}

void expect_failure(const ProcessOutcome& r, int code, const std::string& mentions) {
  ASSERT_TRUE(r.exited) << r;
  EXPECT_EQ(r.code, code) << r;
  EXPECT_EQ(r.out, "") << r;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r;
  EXPECT_NE(r.err.find(mentions), std::string::npos) << "expected '" << mentions << "' in\n" << r;
}

}  // namespace echoloc::testing
