// hale modes: the flexible modes of an aircraft's structural model.
#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>

#include "cli/app/requests.hpp"
#include "cli/command.hpp"
#include "cli/options.hpp"
#include "models/aircraft.hpp"

namespace {
int run_modes(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  std::string aircraft_file;
  std::vector<std::string> sets;
  desc.add_options()("aircraft", po::value(&aircraft_file)->required(), "aircraft YAML file")(
      "set", po::value(&sets)->composing(), "override an aircraft data value: <path>=<value>")(
      "json", "print JSON");
  po::variables_map vm;
  if (!hale::cli::parse_options("modes", "--aircraft FILE [--json]", desc, args, vm)) return 0;
  const auto ac = hale::models::load_aircraft(aircraft_file, hale::cli::collect_overrides(sets));
  const nlohmann::json record = hale::app::modes_json(*ac);
  const auto& modes = record["modes"];
  if (vm.count("json")) {
    std::cout << record.dump(2) << "\n";
    return 0;
  }
  std::cout << "mode  frequency_hz  damping  label\n";
  for (const auto& m : modes)
    std::cout << std::setw(4) << m["mode"].get<int>() << "  " << std::setw(12) << std::fixed
              << std::setprecision(4) << m["frequency_hz"].get<double>() << "  " << std::setw(7)
              << std::setprecision(4) << m["damping_ratio"].get<double>() << "  "
              << m["label"].get<std::string>() << "\n";
  return 0;
}
}  // namespace

HALE_REGISTER_VERB("modes", "list the flexible modes of an aircraft", run_modes);
