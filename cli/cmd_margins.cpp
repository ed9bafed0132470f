// hale margins: classical and disk margins at the elevator input of the continuous closed loop,
// at the scenario's trim or at a time of its nominal trajectory, with the eigenvalues there.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>

#include "cli/app/requests.hpp"
#include "cli/command.hpp"
#include "cli/options.hpp"
#include "common/error.hpp"
#include "linearize/elevator_margins.hpp"
#include "sim/scenario.hpp"

namespace {

double db(double factor) { return 20.0 * std::log10(factor); }

void print_modes(const char* title, const std::vector<hale::linearize::ModeInfo>& modes) {
  std::cout << title << "\n    real_per_s    imag_radps  freq_hz  damping  label\n";
  for (const auto& m : modes)
    std::cout << "  " << std::setw(12) << std::setprecision(5) << m.eigenvalue.real() << "  "
              << std::setw(12) << m.eigenvalue.imag() << "  " << std::setw(7)
              << std::setprecision(4) << m.natural_frequency_hz << "  " << std::setw(7)
              << m.damping_ratio << "  " << m.label << "\n";
}

int run_margins(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  std::string scenario_file;
  double at = 0.0;
  double extra_delay = 0.0;
  std::vector<std::string> sets;
  desc.add_options()("scenario", po::value(&scenario_file)->required(), "scenario YAML file")(
      "at", po::value(&at),
      "linearise at this time of the nominal trajectory [s] (default: at trim)")(
      "extra-delay-s", po::value(&extra_delay)->default_value(0.0),
      "added to every sensor delay [s], e.g. half a sample for the hold")(
      "set", po::value(&sets)->composing(),
      "override a data value: scenario.|aircraft.|fcs.<path>=<value>")(
      "modes", "also print the eigenvalues of the plant and of the closed loop")(
      "json", "print JSON on stdout");
  po::variables_map vm;
  if (!hale::cli::parse_options("margins", "--scenario FILE [--at TIME] [--modes] [--json]", desc,
                                args, vm))
    return 0;
  hale::app::check_margins_delay(extra_delay);
  const auto scenario = hale::sim::load_scenario(scenario_file, hale::cli::collect_overrides(sets));
  const hale::linearize::ElevatorMarginSettings settings = hale::app::elevator_margin_settings(
      scenario, vm.count("at") ? std::optional<double>(at) : std::nullopt, extra_delay);
  std::cerr << "hale margins: " << scenario_file
            << (settings.time_s ? " at t = " + std::to_string(at) + " s" : std::string(" at trim"))
            << "\n";
  const auto r = hale::linearize::elevator_margins(scenario, settings);
  const auto& m = r.margins;
  if (vm.count("json")) {
    const nlohmann::json j = hale::app::margins_json(r, scenario_file, vm.count("modes") > 0);
    std::cout << j.dump(2) << "\n";
    return r.ok ? 0 : 1;
  }
  if (!r.ok) {
    std::cout << "failed: " << r.reason << "\n";
    return 1;
  }
  std::cout << std::setprecision(4) << std::fixed;
  std::cout << "loop broken at the elevator input ("
            << (r.at_trim ? std::string("trim") : "t = " + std::to_string(r.time_s) + " s") << ", "
            << r.loop.nx() << " states)\n";
  std::cout << "closed loop " << (m.closed_loop_stable ? "stable" : "UNSTABLE")
            << ", largest real part " << m.closed_loop_max_real << " 1/s\n";
  std::cout << "gain margin:  +" << db(m.gain_margin_up) << " dB at "
            << m.gain_margin_up_frequency_radps << " rad/s";
  if (m.gain_margin_down > 0.0) std::cout << ", " << db(m.gain_margin_down) << " dB (decrease)";
  std::cout << "\nphase margin: " << m.phase_margin_deg << " deg at "
            << m.phase_margin_frequency_radps << " rad/s\n";
  std::cout << "disk margin:  alpha = " << m.alpha << ", b = " << m.b << " at "
            << m.disk_frequency_radps << " rad/s: gain [" << db(m.disk.gain_low) << ", +"
            << db(m.disk.gain_high) << "] dB, phase +-" << m.disk.phase_deg
            << " deg (required b >= 0.5: "
            << (m.closed_loop_stable && m.b >= 0.5 ? "met" : "NOT met") << ")\n";
  if (vm.count("modes")) {
    std::cout << std::defaultfloat;
    print_modes("plant eigenvalues:", r.plant_modes);
    print_modes("closed-loop eigenvalues (elevator loop):", r.closed_loop_modes);
  }
  return 0;
}
}  // namespace

HALE_REGISTER_VERB("margins", "classical and disk margins at the elevator input of the closed loop",
                   run_margins);
