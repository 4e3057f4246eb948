#include "cli/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <unistd.h>

#include "cli/command.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kRedraw = std::chrono::milliseconds(100);  // at most ten redraws a second

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

}  // namespace

po::options_description progress_options() {
  po::options_description d("Progress (on stderr)");
  // clang-format off
  d.add_options()("quiet", po::bool_switch(), "no progress bar")
      ("verbose", po::bool_switch(), "one line per segment instead of the bar (also when stderr is not a terminal)");
  // clang-format on
  return d;
}

Verbosity verbosity(const po::variables_map& vm) {
  const bool quiet = vm.count("quiet") && vm["quiet"].as<bool>(),
             verbose = vm.count("verbose") && vm["verbose"].as<bool>();
  if (quiet && verbose) throw UsageError("give at most one of --quiet and --verbose");
  return quiet ? Verbosity::Quiet : verbose ? Verbosity::Verbose : Verbosity::Normal;
}

bool is_terminal(const std::ostream& s) { return (&s == &std::cerr || &s == &std::clog) && ::isatty(STDERR_FILENO); }

std::string progress_line(const std::string& label, int done, int total, double elapsed_s, int bar) {
  const double fraction = total > 0 ? std::clamp(double(done) / total, 0.0, 1.0) : 1.0;
  const int filled = static_cast<int>(fraction * bar);
  std::string b(static_cast<std::size_t>(filled), '=');
  if (filled < bar) b += done > 0 ? ">" : " ";
  b.resize(static_cast<std::size_t>(bar), ' ');
  const double rate = elapsed_s > 0.0 ? done / elapsed_s : 0.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "  %d/%d segments  %.1f/s  ", done, total, rate);
  std::string left = done >= total ? clock_text(elapsed_s) + " total"
                     : rate > 0.0  ? clock_text((total - done) / rate) + " left"
                                   : "--:-- left";
  return label + " [" + b + "]" + buf + left;
}

Progress::Progress(std::ostream& err, std::string label, Verbosity verbosity, bool terminal)
    : err_(err),
      label_(std::move(label)),
      bar_(verbosity == Verbosity::Normal && terminal),
      verbose_(verbosity == Verbosity::Verbose),
      start_(Clock::now()),
      drawn_(start_ - kRedraw) {}

Progress::~Progress() { finish(); }

void Progress::step(int done, int total, const std::string& line) {
  done_ = done;
  total_ = total;
  if (verbose_) err_ << label_ << " " << done << "/" << total << ": " << line << "\n" << std::flush;
  if (bar_ && Clock::now() - drawn_ >= kRedraw) draw();
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (!drawn_any_) return;
  draw();
  err_ << "\n" << std::flush;
}

void Progress::draw() {
  drawn_ = Clock::now();
  drawn_any_ = true;
  const double elapsed = std::chrono::duration<double>(drawn_ - start_).count();
  // \r returns to the line's start; \x1b[K clears what a longer previous line left behind.
  err_ << "\r" << progress_line(label_, done_, total_, elapsed) << "\x1b[K" << std::flush;
}

}  // namespace echoloc
