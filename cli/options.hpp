#pragma once
// Shared option handling for the verbs: Boost.Program_options with --help on every verb, and
// repeated --set key.path=value overrides.
#include <boost/program_options.hpp>

#include <string>
#include <vector>

#include "common/yaml_access.hpp"

namespace hale::cli {

namespace po = boost::program_options;

// Parses args against `desc` (and positional names if any). Returns false if --help was given,
// after printing usage. Unknown options and bad values throw hale::InputError.
bool parse_options(const std::string& verb, const std::string& usage, po::options_description& desc,
                   const std::vector<std::string>& args, po::variables_map& vm);

// A numeric option's value must lie in [lo, hi]; otherwise an InputError naming the verb, the
// option, the value and the range with its unit.
void require_option_in(const std::string& verb, const std::string& option, double value, double lo,
                       double hi, const std::string& unit);

// Converts the collected --set strings into overrides.
Overrides collect_overrides(const std::vector<std::string>& set_args);

}  // namespace hale::cli
