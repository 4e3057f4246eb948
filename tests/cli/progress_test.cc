// The progress bar of long runs (cli/progress.h): what a line says, drawn only on a
// terminal, silent with --quiet or off a terminal, one line per segment with --verbose.
#include "cli/progress.h"

#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cli/command.h"

namespace echoloc {
namespace {

TEST(Progress, LineShowsSegmentsRateAndTimeLeft) {
  const std::string line = progress_line("evaluate", 15, 60, 5.0, 20);
  EXPECT_EQ(line.rfind("evaluate [=====>              ]", 0), 0u) << line;
  EXPECT_NE(line.find("15/60 segments"), std::string::npos) << line;
  EXPECT_NE(line.find("3.0/s"), std::string::npos) << line;
  EXPECT_NE(line.find("0:15 left"), std::string::npos) << line;  // 45 segments at 3 a second
  const std::string done = progress_line("batch", 60, 60, 125.0, 20);
  EXPECT_NE(done.find("[" + std::string(20, '=') + "]"), std::string::npos) << done;
  EXPECT_NE(done.find("2:05 total"), std::string::npos) << done;
  EXPECT_NE(progress_line("batch", 0, 60, 0.0).find("--:-- left"), std::string::npos);
  EXPECT_NE(progress_line("batch", 1, 7200, 1.0).find("1:59:59 left"), std::string::npos);
}

TEST(Progress, BarOnlyOnATerminal) {
  std::ostringstream tty, pipe, quiet;
  {
    Progress on(tty, "evaluate", Verbosity::Normal, true);
    Progress off(pipe, "evaluate", Verbosity::Normal, false);
    Progress q(quiet, "evaluate", Verbosity::Quiet, true);
    for (int k = 1; k <= 3; ++k) {
      on.step(k, 3, "segment");
      off.step(k, 3, "segment");
      q.step(k, 3, "segment");
    }
  }  // finish() on destruction
  EXPECT_EQ(pipe.str(), "");
  EXPECT_EQ(quiet.str(), "");
  const std::string s = tty.str();
  EXPECT_EQ(s.front(), '\r');
  EXPECT_EQ(s.back(), '\n');
  EXPECT_NE(s.find("3/3 segments"), std::string::npos) << s;  // the final bar
  EXPECT_EQ(s.find("segment\n"), std::string::npos);          // no per-segment lines
}

TEST(Progress, VerbosePrintsALinePerSegment) {
  std::ostringstream err;
  Progress p(err, "batch", Verbosity::Verbose, false);
  p.step(1, 2, "frames 0..0: 1 solutions");
  p.step(2, 2, "frames 1..1: 0 solutions");
  p.finish();
  EXPECT_EQ(err.str(), "batch 1/2: frames 0..0: 1 solutions\nbatch 2/2: frames 1..1: 0 solutions\n");
}

TEST(Progress, QuietAndVerboseTogetherIsAUsageError) {
  namespace po = boost::program_options;
  po::options_description d = progress_options();
  po::variables_map vm;
  po::store(po::command_line_parser(std::vector<std::string>{"--quiet", "--verbose"}).options(d).run(), vm);
  po::notify(vm);
  EXPECT_THROW(verbosity(vm), UsageError);
  po::variables_map none;
  po::store(po::command_line_parser(std::vector<std::string>{}).options(d).run(), none);
  po::notify(none);
  EXPECT_EQ(verbosity(none), Verbosity::Normal);
}

}  // namespace
}  // namespace echoloc
