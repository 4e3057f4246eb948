#pragma once
// Progress of long runs (batch, evaluate) on stderr: a bar with segments done, rate and time
// left, redrawn in place (\r) when stderr is a terminal and silent when it is not; --quiet
// silences it, --verbose prints one line per segment instead (terminal or not).
#include <chrono>
#include <iosfwd>
#include <string>

#include <boost/program_options.hpp>

namespace echoloc {

enum class Verbosity { Quiet, Normal, Verbose };

// --quiet and --verbose, and the verbosity they ask for (UsageError for both).
boost::program_options::options_description progress_options();
Verbosity verbosity(const boost::program_options::variables_map& vm);

// True if `s` is std::cerr or std::clog and stderr is a terminal (isatty).
bool is_terminal(const std::ostream& s);

// "label [=========>          ]  12/60 segments  3.4/s  0:14 left", `bar` characters wide.
std::string progress_line(const std::string& label, int done, int total, double elapsed_s, int bar = 24);

class Progress {
 public:
  // `terminal`: whether the bar may be drawn (is_terminal(err) in the CLI).
  Progress(std::ostream& err, std::string label, Verbosity verbosity, bool terminal);
  ~Progress();  // finish()

  // Segment `done` of `total` is finished; `line` describes it (printed with Verbose).
  void step(int done, int total, const std::string& line);
  // Draws the final bar and ends its line (once, and only if a bar was drawn).
  void finish();

 private:
  std::ostream& err_;
  std::string label_;
  int done_ = 0, total_ = 0;
  bool bar_, verbose_, drawn_any_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_, drawn_;
  void draw();
};

}  // namespace echoloc
