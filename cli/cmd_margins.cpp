// hale margins: classical and disk margins at the elevator input of the continuous closed loop,
// at the scenario's trim or at a time of its nominal trajectory, with the eigenvalues there.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "common/error.hpp"
#include "linearize/elevator_margins.hpp"
#include "sim/scenario.hpp"

namespace {

double db(double factor) { return 20.0 * std::log10(factor); }

// JSON has no infinity: an absent margin is null.
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json modes_json(const std::vector<hale::linearize::ModeInfo>& modes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : modes)
    out.push_back({{"real_per_s", m.eigenvalue.real()},
                   {"imag_radps", m.eigenvalue.imag()},
                   {"natural_frequency_hz", m.natural_frequency_hz},
                   {"damping_ratio", m.damping_ratio},
                   {"label", m.label}});
  return out;
}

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
  hale::cli::require_option_in("margins", "--extra-delay-s", extra_delay, 0.0, 1.0, "s");
  const auto scenario = hale::sim::load_scenario(scenario_file, hale::cli::collect_overrides(sets));
  if (vm.count("at"))
    hale::cli::require_option_in("margins", "--at", at, 0.0, scenario.end_s,
                                 "s (a time of the nominal run)");
  hale::linearize::ElevatorMarginSettings settings;
  if (vm.count("at")) settings.time_s = at;
  settings.extra_sensor_delay_s = extra_delay;
  std::cerr << "hale margins: " << scenario_file
            << (settings.time_s ? " at t = " + std::to_string(at) + " s" : std::string(" at trim"))
            << "\n";
  const auto r = hale::linearize::elevator_margins(scenario, settings);
  const auto& m = r.margins;
  if (vm.count("json")) {
    nlohmann::json j = {{"ok", r.ok}, {"scenario", scenario_file}};
    if (!r.ok) {
      j["reason"] = r.reason;
    } else {
      j["point"] = r.at_trim ? nlohmann::json("trim") : nlohmann::json(r.time_s);
      j["loop_states"] = r.loop.nx();
      j["closed_loop_stable"] = m.closed_loop_stable;
      j["closed_loop_max_real_per_s"] = m.closed_loop_max_real;
      j["classical"] = {
          {"gain_margin_up", finite_or_null(m.gain_margin_up)},
          {"gain_margin_up_db", finite_or_null(db(m.gain_margin_up))},
          {"gain_margin_up_frequency_radps", m.gain_margin_up_frequency_radps},
          {"gain_margin_down", m.gain_margin_down},
          {"gain_margin_down_db", m.gain_margin_down > 0.0 ? nlohmann::json(db(m.gain_margin_down))
                                                           : nlohmann::json(nullptr)},
          {"phase_margin_deg", finite_or_null(m.phase_margin_deg)},
          {"phase_margin_frequency_radps", m.phase_margin_frequency_radps}};
      j["disk"] = {{"alpha", m.alpha},
                   {"b", m.b},
                   {"s_minus_t_peak", m.s_minus_t_peak},
                   {"frequency_radps", m.disk_frequency_radps},
                   {"gain_low", m.disk.gain_low},
                   {"gain_high", finite_or_null(m.disk.gain_high)},
                   {"gain_db", finite_or_null(db(m.disk.gain_high))},
                   {"phase_deg", m.disk.phase_deg},
                   {"required_b", 0.5},
                   {"meets_requirement", m.closed_loop_stable && m.b >= 0.5}};
      if (vm.count("modes")) {
        j["plant_modes"] = modes_json(r.plant_modes);
        j["closed_loop_modes"] = modes_json(r.closed_loop_modes);
      }
    }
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
