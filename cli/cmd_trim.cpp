// hale trim: the equilibrium of the aircraft at a given EAS, altitude and flight-path angle.
#include <iomanip>
#include <iostream>
#include <numbers>

#include "cli/app/requests.hpp"
#include "cli/command.hpp"
#include "cli/options.hpp"
#include "common/error.hpp"
#include "models/aircraft.hpp"
#include "sim/result_io.hpp"
#include "sim/trim.hpp"

namespace {
int run_trim(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  std::string aircraft_file;
  double veas = 0.0;
  double altitude = 0.0;
  double gamma_deg = 0.0;
  std::vector<std::string> sets;
  desc.add_options()("aircraft", po::value(&aircraft_file)->required(), "aircraft YAML file")(
      "veas", po::value(&veas)->required(), "equivalent airspeed [m/s]")(
      "altitude", po::value(&altitude)->default_value(0.0), "altitude of the CG above ground [m]")(
      "gamma-deg", po::value(&gamma_deg)->default_value(0.0), "flight-path angle [deg]")(
      "set", po::value(&sets)->composing(), "override an aircraft data value: <path>=<value>")(
      "json", "print JSON");
  po::variables_map vm;
  if (!hale::cli::parse_options("trim", "--aircraft FILE --veas V [--altitude H] [--gamma-deg G]",
                                desc, args, vm))
    return 0;
  hale::app::check_trim_request(veas, altitude, gamma_deg);
  const auto ac = hale::models::load_aircraft(aircraft_file, hale::cli::collect_overrides(sets));
  const hale::sim::Dynamics dyn(ac);
  const auto t = hale::sim::trim(dyn, {veas, altitude, gamma_deg * std::numbers::pi / 180.0});
  const auto j = hale::sim::trim_to_json(t);
  if (vm.count("json")) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << std::setprecision(6);
    for (const auto& [k, v] : j.items())
      std::cout << std::setw(20) << std::left << k << " " << v << "\n";
  }
  if (!t.converged) std::cerr << "hale trim: no equilibrium found: " << t.reason << "\n";
  return t.converged ? 0 : 1;
}
}  // namespace

HALE_REGISTER_VERB("trim", "trim the aircraft at an airspeed, altitude and flight-path angle",
                   run_trim);
