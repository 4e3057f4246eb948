#include "cli/command.h"

#include <ostream>

namespace echoloc {
namespace po = boost::program_options;

// Parses args against `desc`; prints help and returns false for --help.
bool parse(const std::string& usage, po::options_description& desc, const std::vector<std::string>& args,
           po::variables_map& vm, Context& ctx) {
  desc.add_options()("help,h", "show this help");
  po::store(po::command_line_parser(args).options(desc).positional({}).run(), vm);
  if (vm.count("help")) {
    ctx.out << "usage: " << usage << "\n\n" << desc << "\n";
    return false;
  }
  po::notify(vm);
  return true;
}

std::string required(const po::variables_map& vm, const char* name) {
  if (!vm.count(name)) throw UsageError(std::string("missing --") + name);
  return vm[name].as<std::string>();
}

}  // namespace echoloc
