#pragma once
// Every tuning value in one file: `--config F` reads an echoloc-config/1 document (JSON,
// docs/FORMATS.md; design in docs/config.md) whose sections are the option groups of cli/
// ("relocation", "mcl", "local-map") and whose keys are their long option names, with values
// as on the command line (degrees where the name ends in -deg). Built on the program_options
// descriptions themselves: an option added to a group is a key of its section, its default in
// `echoloc config --defaults`, with no more code. Values given on the command line win over
// the file's. Internal to cli/.
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "cli/command.h"

namespace echoloc {

// A section of the file: its key and its options with their defaults.
struct ConfigSection {
  const char* name;
  boost::program_options::options_description (*describe)();
};

// Every section, in the order `config --defaults` prints them. A new option group becomes a
// section by one line here.
const std::vector<ConfigSection>& config_sections();

// The `--config F` option of a command whose options hold the groups of `sections` (names
// from config_sections()): parse() (cli/command.h) then reads F after the command line.
boost::program_options::options_description config_option(const std::vector<std::string>& sections);

// If vm holds --config F: checks all of F (unknown sections or keys, wrong types: InputError
// "F: <section>: <problem>") and stores the values of F's sections of desc's --config option
// that the command line did not give. Called by parse() between store and notify.
void apply_config_file(const boost::program_options::options_description& desc,
                       boost::program_options::variables_map& vm);

// Every section with every option at its default (null: no fixed default, e.g. the log's
// range limits), as an echoloc-config/1 document.
std::string default_config();

// `echoloc config --defaults`.
int config_command(const std::vector<std::string>& args, Context& ctx);

}  // namespace echoloc
