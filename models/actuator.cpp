#include "models/actuator.hpp"

#include <algorithm>
#include <cassert>
#include <numbers>
#include <sstream>
#include <string>

namespace hale::models {
namespace {
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
// Servo bandwidths and rates of any aircraft control surface lie far below these.
constexpr double kMaxNaturalFrequencyRadps = 1e4;
constexpr double kMaxRateLimitDps = 1e4;

}  // namespace

ActuatorParams load_actuator(const YamlMap& surface) {
  surface.allow_only(
      {"natural_frequency_radps", "damping_ratio", "min_deg", "max_deg", "rate_limit_dps"});
  ActuatorParams p;
  p.natural_frequency_radps =
      surface.positive_at_most("natural_frequency_radps", kMaxNaturalFrequencyRadps);
  p.damping_ratio = surface.number_in("damping_ratio", 0.05, 5.0);
  const double min_deg = surface.number_in("min_deg", -180.0, 180.0);
  const double max_deg = surface.number_in("max_deg", -180.0, 180.0);
  if (!(max_deg > min_deg)) {
    std::ostringstream v;
    v << max_deg;
    surface.fail("max_deg", v.str(), "a limit above min_deg");
  }
  p.min_rad = min_deg * kRadPerDeg;
  p.max_rad = max_deg * kRadPerDeg;
  p.rate_limit_radps = surface.positive_at_most("rate_limit_dps", kMaxRateLimitDps) * kRadPerDeg;
  return p;
}

ActuatorSet load_actuators(const YamlMap& root) {
  root.allow_only({"elevator", "aileron", "rudder"});
  return {load_actuator(root.map("elevator")), load_actuator(root.map("aileron")),
          load_actuator(root.map("rudder"))};
}

ActuatorDerivative actuator_derivative(const ActuatorParams& params, double command_rad,
                                       double position_rad, double rate_radps,
                                       double bandwidth_factor) noexcept {
  assert(bandwidth_factor > 0.0);
  const double w = bandwidth_factor * params.natural_frequency_radps;
  const double c = std::clamp(command_rad, params.min_rad, params.max_rad);
  const double r = params.rate_limit_radps;
  const double accel = w * w * (c - position_rad) - 2.0 * params.damping_ratio * w * rate_radps;

  ActuatorDerivative d;
  // On a position stop the surface is held; a step past the stop is pulled back at rate w.
  d.position_dot_radps = std::clamp(rate_radps, -r, r);
  if (position_rad >= params.max_rad)
    d.position_dot_radps = std::min(d.position_dot_radps, -w * (position_rad - params.max_rad));
  if (position_rad <= params.min_rad)
    d.position_dot_radps = std::max(d.position_dot_radps, -w * (position_rad - params.min_rad));
  // At the rate limit the rate state is held; an integrator step that overshoots the limit is
  // pulled back with the servo's own damping rate 2 zeta w, so the state cannot wind up.
  const double pull_back = 2.0 * params.damping_ratio * w;
  d.rate_dot_radps2 = accel;
  if (rate_radps >= r) d.rate_dot_radps2 = std::min(accel, -pull_back * (rate_radps - r));
  if (rate_radps <= -r) d.rate_dot_radps2 = std::max(accel, -pull_back * (rate_radps + r));
  return d;
}

}  // namespace hale::models
