// The checks of hale trim and hale margins, and the JSON records of hale modes and hale margins
// (requests.hpp).
#include <cmath>

#include "cli/app/requests.hpp"
#include "cli/options.hpp"
#include "sim/trim.hpp"

namespace hale::app {
namespace {

double db(double factor) { return 20.0 * std::log10(factor); }

// JSON has no infinity: an absent margin is null.
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json modes_list(const std::vector<linearize::ModeInfo>& modes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : modes)
    out.push_back({{"real_per_s", m.eigenvalue.real()},
                   {"imag_radps", m.eigenvalue.imag()},
                   {"natural_frequency_hz", m.natural_frequency_hz},
                   {"damping_ratio", m.damping_ratio},
                   {"label", m.label}});
  return out;
}

}  // namespace

void check_trim_request(double veas, double altitude, double gamma_deg) {
  using hale::cli::require_option_in;
  using namespace hale::sim;  // the envelope's limits
  require_option_in("trim", "--veas", veas, kMinVeasMps, kMaxVeasMps, "m/s");
  require_option_in("trim", "--altitude", altitude, kMinAltitudeM, kMaxAltitudeM, "m");
  require_option_in("trim", "--gamma-deg", gamma_deg, -kMaxAbsGammaDeg, kMaxAbsGammaDeg, "deg");
}

nlohmann::json modes_json(const models::Aircraft& ac) {
  const auto& s = ac.structure;
  nlohmann::json modes = nlohmann::json::array();
  for (int i = 0; i < s.mode_count(); ++i)
    modes.push_back({{"mode", i + 1},
                     {"frequency_hz", s.frequencies_hz()(i)},
                     {"damping_ratio", s.damping_ratios()(i)},
                     {"label", s.labels()[static_cast<std::size_t>(i)]}});
  return nlohmann::json{{"aircraft", ac.name}, {"modes", modes}};
}

void check_margins_delay(double extra_delay_s) {
  hale::cli::require_option_in("margins", "--extra-delay-s", extra_delay_s, 0.0, 1.0, "s");
}

linearize::ElevatorMarginSettings elevator_margin_settings(const sim::Scenario& scenario,
                                                           std::optional<double> at_s,
                                                           double extra_delay_s) {
  if (at_s)
    hale::cli::require_option_in("margins", "--at", *at_s, 0.0, scenario.end_s,
                                 "s (a time of the nominal run)");
  linearize::ElevatorMarginSettings settings;
  if (at_s) settings.time_s = *at_s;
  settings.extra_sensor_delay_s = extra_delay_s;
  return settings;
}

nlohmann::json margins_json(const linearize::ElevatorMargins& r, const std::string& scenario_file,
                            bool with_modes) {
  const auto& m = r.margins;
  nlohmann::json j = {{"ok", r.ok}, {"scenario", scenario_file}};
  if (!r.ok) {
    j["reason"] = r.reason;
    return j;
  }
  j["point"] = r.at_trim ? nlohmann::json("trim") : nlohmann::json(r.time_s);
  j["loop_states"] = r.loop.nx();
  j["closed_loop_stable"] = m.closed_loop_stable;
  j["closed_loop_max_real_per_s"] = m.closed_loop_max_real;
  j["classical"] = {
      {"gain_margin_up", finite_or_null(m.gain_margin_up)},
      {"gain_margin_up_db", finite_or_null(db(m.gain_margin_up))},
      {"gain_margin_up_frequency_radps", m.gain_margin_up_frequency_radps},
      {"gain_margin_down", m.gain_margin_down},
      {"gain_margin_down_db",
       m.gain_margin_down > 0.0 ? nlohmann::json(db(m.gain_margin_down)) : nlohmann::json(nullptr)},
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
  if (with_modes) {
    j["plant_modes"] = modes_list(r.plant_modes);
    j["closed_loop_modes"] = modes_list(r.closed_loop_modes);
  }
  return j;
}

}  // namespace hale::app
