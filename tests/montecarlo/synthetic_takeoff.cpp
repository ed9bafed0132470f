#include "tests/montecarlo/synthetic_takeoff.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include "common/error.hpp"

namespace hale::mc::testing {
namespace {

double value_of(const RunCase& c, const std::string& path) {
  double v = synthetic_nominal(path);
  for (const auto& o : c.overrides)
    if (o.path == path) v = std::stod(o.value);
  return v;
}

bool wind_enabled(const RunCase& c) {
  bool on = true;
  for (const auto& o : c.overrides)
    if (o.path == "scenario.wind.enabled") on = o.value == "true";
  return on;
}

}  // namespace

const std::map<std::string, double>& synthetic_nominal_data() {
  static const std::map<std::string, double> data = {
      {"scenario.initial.veas_mps", 10.0},       {"aircraft.uncertainty.cm_alpha_factor", 1.0},
      {"aircraft.uncertainty.cm_q_factor", 1.0}, {"scenario.wind.gust.gradient_m", 20.0},
      {"scenario.wind.gust.energy_m3ps2", 1.2},  {"scenario.wind.gust.start_s", 8.0},
      {"scenario.wind.gust.sign", 1.0},
  };
  return data;
}

double synthetic_nominal(const std::string& path) {
  const auto& data = synthetic_nominal_data();
  const auto it = data.find(path);
  if (it == data.end()) throw InputError("synthetic data", path, "", "an existing data path");
  return it->second;
}

double gust_amplitude_mps(double energy_m3ps2, double gradient_m) {
  return std::sqrt(4.0 * energy_m3ps2 / (3.0 * gradient_m));
}

RunResult synthetic_takeoff(const RunCase& c, const SyntheticOptions& options) {
  if (options.delay_ms > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(options.delay_ms));
  RunResult r;
  if (options.fail_every > 0 && c.index % options.fail_every == options.fail_every - 1) {
    r.status = RunStatus::kGroundContact;
    r.reason = "altitude below 0 m at t = 9.3 s";
    return r;
  }
  const double v_mps = value_of(c, "scenario.initial.veas_mps");
  const double cm_alpha = value_of(c, "aircraft.uncertainty.cm_alpha_factor");
  const double cm_q = value_of(c, "aircraft.uncertainty.cm_q_factor");
  const double h_m = value_of(c, "scenario.wind.gust.gradient_m");
  const double energy = value_of(c, "scenario.wind.gust.energy_m3ps2");
  const double start_s = value_of(c, "scenario.wind.gust.start_s");
  const double sign = value_of(c, "scenario.wind.gust.sign");
  const double u_ds = gust_amplitude_mps(energy, h_m);
  const double gain = 0.8 * cm_q / cm_alpha;  // stiffer pitch, less altitude lost
  const double release_s = 5.0;
  const double climb_mps = 0.1 * v_mps - 0.3;
  const double pi = std::numbers::pi;

  const auto n = static_cast<std::size_t>(std::lround(options.end_s / options.step_s)) + 1;
  std::vector<double> altitude(n);
  r.time_s.resize(n);
  double min_after_release = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * options.step_s;
    double h = t > release_s ? climb_mps * (t - release_s) : 0.0;
    const double tau = std::min(t - start_s, 2.0 * h_m / v_mps);
    if (wind_enabled(c) && tau > 0.0)
      h -= sign * gain * 0.5 * u_ds * (tau - h_m / (pi * v_mps) * std::sin(pi * v_mps * tau / h_m));
    r.time_s[i] = t;
    altitude[i] = h;
    if (t >= release_s) min_after_release = std::min(min_after_release, h);
  }
  r.channels["altitude_m"] = std::move(altitude);
  r.metrics["gust_amplitude_mps"] = u_ds;
  r.metrics["min_altitude_after_release_m"] = min_after_release;
  r.metrics["peak_alpha_rad"] = 0.1 + u_ds / v_mps;
  return r;
}

}  // namespace hale::mc::testing
