#include "cli/command.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <ostream>

#include "cli/config_file.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

// Options renamed for one name per concept (docs/config.md): the old spellings still work
// where the command has the new name. Old name -> new name.
const std::map<std::string, std::string> kRenamed{
    {"sigma", "range-sigma"},
    {"sigma-per-metre", "range-sigma-per-metre"},
    {"mcl-sigma", "mcl-range-sigma"},
    {"mcl-sigma-per-metre", "mcl-range-sigma-per-metre"},
};

std::vector<std::string> current_names(std::vector<std::string> args, const po::options_description& desc) {
  for (std::string& a : args) {
    if (a.rfind("--", 0) != 0) continue;
    const std::size_t end = std::min(a.find('='), a.size());
    const auto it = kRenamed.find(a.substr(2, end - 2));
    if (it != kRenamed.end() && desc.find_nothrow(it->second, false)) a = "--" + it->second + a.substr(end);
  }
  return args;
}

}  // namespace

// Parses args against `desc`; prints help and returns false for --help.
bool parse(const std::string& usage, po::options_description& desc, const std::vector<std::string>& args,
           po::variables_map& vm, Context& ctx) {
  desc.add_options()("help,h", "show this help");
  po::store(po::command_line_parser(current_names(args, desc)).options(desc).positional({}).run(), vm);
  if (vm.count("help")) {
    ctx.out << "usage: " << usage << "\n\n" << desc << "\n";
    return false;
  }
  apply_config_file(desc, vm);  // --config F: the file's values where the command line gave none
  po::notify(vm);
  return true;
}

std::vector<double> numbers(const std::string& text, std::size_t n, const char* option) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data() + start, text.data() + comma, v);
    if (ec != std::errc() || end != text.data() + comma || !std::isfinite(v)) break;
    out.push_back(v);
    start = comma + 1;
  }
  if (out.size() != n || start != text.size() + 1)
    throw UsageError(std::string("--") + option + " '" + text + "' must be " + std::to_string(n) +
                     " comma-separated numbers");
  return out;
}

std::string required(const po::variables_map& vm, const char* name) {
  if (!vm.count(name)) throw UsageError(std::string("missing --") + name);
  return vm[name].as<std::string>();
}

FrameRange frames_of(const boost::program_options::variables_map& vm, const SonarLog& log) {
  const int last = static_cast<int>(log.frames.size()) - 1;
  if (!vm.count("frames")) return {0, last};
  const FrameRange r = parse_frames(vm["frames"].as<std::string>());
  if (r.last > last)
    throw UsageError("--frames " + vm["frames"].as<std::string>() + " exceeds the log's " + std::to_string(last + 1) +
                     " frames");
  return r;
}

}  // namespace echoloc
