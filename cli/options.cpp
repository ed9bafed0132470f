#include "cli/options.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include "common/error.hpp"

namespace hale::cli {
namespace {

// Boost accepts "nan" and "inf" for a double option; no option of any verb means either.
void require_finite_numbers(const std::string& verb, const po::variables_map& vm) {
  for (const auto& [name, value] : vm) {
    const auto* number = boost::any_cast<double>(&value.value());
    if (number == nullptr || std::isfinite(*number)) continue;
    std::ostringstream shown;
    shown << *number;
    throw InputError("hale " + verb, "--" + name, shown.str(), "a finite number");
  }
}

}  // namespace

bool parse_options(const std::string& verb, const std::string& usage, po::options_description& desc,
                   const std::vector<std::string>& args, po::variables_map& vm) {
  desc.add_options()("help,h", "show this help");
  try {
    po::store(po::command_line_parser(args).options(desc).run(), vm);
    if (vm.count("help")) {
      std::cout << "usage: hale " << verb << " " << usage << "\n\n" << desc << "\n";
      return false;
    }
    po::notify(vm);
    require_finite_numbers(verb, vm);
  } catch (const po::error& e) {
    throw InputError(std::string("hale ") + verb + ": " + e.what() + " (see --help)");
  }
  return true;
}

void require_option_in(const std::string& verb, const std::string& option, double value, double lo,
                       double hi, const std::string& unit) {
  if (value >= lo && value <= hi) return;
  std::ostringstream got, range;
  got << value;
  range << "a value in [" << lo << ", " << hi << "]" << (unit.empty() ? "" : " " + unit);
  throw InputError("hale " + verb, option, got.str(), range.str());
}

Overrides collect_overrides(const std::vector<std::string>& set_args) {
  Overrides out;
  for (const auto& s : set_args) out.push_back(parse_override(s));
  return out;
}

}  // namespace hale::cli
