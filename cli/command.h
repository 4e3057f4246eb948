#pragma once
// What the subcommands of the CLI share: the context they write to, usage errors, option
// parsing with --help. Internal to cli/.
#include <iosfwd>
#include <string>
#include <vector>

#include <boost/program_options.hpp>
#include <nlohmann/json_fwd.hpp>

#include "cli/options.h"
#include "geometry/errors.h"
#include "geometry/pose2.h"

namespace echoloc {

// A usage error: bad or missing options (exit status 2).
struct UsageError : Error {
  using Error::Error;
};

struct Context {
  std::ostream& out;
  std::ostream& err;
};

// Parses args against `desc` (adding --help); prints help and returns false for --help.
bool parse(const std::string& usage, boost::program_options::options_description& desc,
           const std::vector<std::string>& args, boost::program_options::variables_map& vm, Context& ctx);

// "a,b,c,..." as exactly n finite numbers; UsageError naming the option otherwise.
std::vector<double> numbers(const std::string& text, std::size_t n, const char* option);

// The value of a required string option; UsageError naming it when missing.
std::string required(const boost::program_options::variables_map& vm, const char* name);

// --frames A:B within the log, or the whole log; UsageError for a range past its end.
FrameRange frames_of(const boost::program_options::variables_map& vm, const SonarLog& log);

int batch(const std::vector<std::string>& args, Context& ctx);  // cli/batch_command.cc
int simulate(const std::vector<std::string>& args, Context& ctx);
int local_map(const std::vector<std::string>& args, Context& ctx);
int render(const std::vector<std::string>& args, Context& ctx);
int map_extract(const std::vector<std::string>& args, Context& ctx);    // echoloc map extract
int map_rasterize(const std::vector<std::string>& args, Context& ctx);  // echoloc map rasterize
int map_move(const std::vector<std::string>& args, Context& ctx);       // echoloc map move
// echoloc align --fit-grid G --fit-carmen L: the dense fit of L's laser points (every `every`-th
// scan) to G's occupied cells from `initial` (relocation/grid_fit.h), rigid and with a scale, as
// JSON {"rigid": {...}, "scaled": {...}}.
nlohmann::json dense_fit(const std::string& grid, const std::string& carmen, int every, const Pose2& initial);
int import_command(const std::vector<std::string>& args, Context& ctx);     // echoloc import carmen
int calibrate_command(const std::vector<std::string>& args, Context& ctx);  // echoloc calibrate
int track_command(const std::vector<std::string>& args, Context& ctx);      // echoloc track
int evaluate_track(const std::vector<std::string>& args, Context& ctx);     // echoloc evaluate --track

}  // namespace echoloc
