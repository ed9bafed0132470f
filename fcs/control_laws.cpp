#include "fcs/control_laws.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "common/error.hpp"

namespace hale::fcs {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// Ranges of fcs.yaml, wide enough for the laws of any aircraft: the shipped gains are 0.01-1.5,
// its rate limits 0.5-60 per second, and a servo's rate limit in actuators.yaml is at most 1e4
// deg/s.
constexpr double kMaxGain = 1000.0;
constexpr double kMaxTimeConstantS = 100.0;
constexpr double kMaxSurfaceRateDegps = 1e4;
constexpr double kMaxThrottleRatePerS = 100.0;
constexpr double kMaxIntegratorLimitDeg = 90.0;
constexpr double kMaxCommandRateDegps = 100.0;   // attitude and bank command rates
constexpr double kMaxReferenceRateMps2 = 100.0;  // EAS and climb-rate reference rates

std::string text_of(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// {min_deg, max_deg, rate_max_degps} of a surface, converted to rad.
CommandLimits read_surface(const YamlMap& m) {
  m.allow_only({"min_deg", "max_deg", "rate_max_degps"});
  CommandLimits c;
  c.min = m.number_in("min_deg", -90.0, 0.0) * kRadPerDeg;
  c.max = m.number_in("max_deg", 0.0, 90.0) * kRadPerDeg;
  if (!(c.max > c.min)) m.fail("max_deg", text_of(c.max / kRadPerDeg), "a value above min_deg");
  c.rate_max_per_s = m.positive_at_most("rate_max_degps", kMaxSurfaceRateDegps) * kRadPerDeg;
  return c;
}

CommandLimits read_throttle(const YamlMap& m) {
  m.allow_only({"min", "max", "rate_max_per_s"});
  CommandLimits c;
  c.min = m.number_in("min", 0.0, 1.0);
  c.max = m.number_in("max", 0.0, 1.0);
  if (!(c.max > c.min)) m.fail("max", text_of(c.max), "a value above min");
  c.rate_max_per_s = m.positive_at_most("rate_max_per_s", kMaxThrottleRatePerS);
  return c;
}

// A gain in [0, kMaxGain]. The signs of the laws are fixed by their structure (docs/fcs.md), so a
// negative gain would turn a feedback loop into a destabilising one.
double gain(const YamlMap& m, const std::string& key) {
  const double v = m.number(key);
  if (!(v >= 0.0 && v <= kMaxGain))
    m.fail(key, m.text(key),
           "a gain in [0, " + text_of(kMaxGain) +
               "] (a gain >= 0: signs are fixed by the law structure)");
  return v;
}

void check_sample_rate_against(const YamlMap& m, const std::string& key, double rate_radps,
                               int sample_rate_hz) {
  // Bandwidths above a fifth of the Nyquist frequency cannot be executed faithfully.
  const double limit = 0.2 * std::numbers::pi * sample_rate_hz;
  if (rate_radps > limit) {
    std::ostringstream e;
    e << "a value below " << limit << " (a fifth of the Nyquist frequency)";
    m.fail(key, text_of(rate_radps), e.str());
  }
}

}  // namespace

ControlLaws load_control_laws(const YamlMap& root) {
  root.allow_only({"sample_rate_hz", "anti_windup", "transition", "surfaces", "sensor_filters",
                   "pitch", "speed", "climb", "roll", "yaw_damper"});
  ControlLaws laws;
  laws.file = root.file();
  laws.sample_rate_hz = root.integer("sample_rate_hz");
  if (laws.sample_rate_hz < 20 || laws.sample_rate_hz > 10000)
    root.fail("sample_rate_hz", std::to_string(laws.sample_rate_hz),
              "an integer rate in [20, 10000] Hz");
  laws.sample_period_s = 1.0 / laws.sample_rate_hz;
  const double fs = laws.sample_rate_hz;
  laws.anti_windup = root.flag("anti_windup");

  const auto transition = root.map("transition");
  transition.allow_only({"fade_time_constant_s"});
  laws.fade_time_constant_s =
      transition.positive_at_most("fade_time_constant_s", kMaxTimeConstantS);

  const auto surfaces = root.map("surfaces");
  surfaces.allow_only({"elevator", "aileron", "rudder", "throttle"});
  laws.elevator = read_surface(surfaces.map("elevator"));
  laws.aileron = read_surface(surfaces.map("aileron"));
  laws.rudder = read_surface(surfaces.map("rudder"));
  laws.throttle = read_throttle(surfaces.map("throttle"));

  const auto filters = root.map("sensor_filters");
  filters.allow_only({"veas", "climb_rate", "pitch_rate", "roll_rate", "yaw_rate"});
  laws.filters.veas = read_filter(filters.map("veas"), fs);
  laws.filters.climb_rate = read_filter(filters.map("climb_rate"), fs);
  laws.filters.pitch_rate = read_filter(filters.map("pitch_rate"), fs);
  laws.filters.roll_rate = read_filter(filters.map("roll_rate"), fs);
  laws.filters.yaw_rate = read_filter(filters.map("yaw_rate"), fs);

  const auto pitch = root.map("pitch");
  pitch.allow_only({"k_theta", "k_theta_i_per_s", "k_q_s", "integrator_limit_deg", "theta_cmd"});
  laws.pitch.k_theta = gain(pitch, "k_theta");
  laws.pitch.k_theta_i_per_s = gain(pitch, "k_theta_i_per_s");
  laws.pitch.k_q_s = gain(pitch, "k_q_s");
  laws.pitch.integrator_limit_rad =
      pitch.positive_at_most("integrator_limit_deg", kMaxIntegratorLimitDeg) * kRadPerDeg;
  {
    const auto tc = pitch.map("theta_cmd");
    tc.allow_only({"min_deg", "max_deg", "rate_max_degps"});
    laws.pitch.theta_cmd.min = tc.number_in("min_deg", -60.0, 60.0) * kRadPerDeg;
    laws.pitch.theta_cmd.max = tc.number_in("max_deg", -60.0, 60.0) * kRadPerDeg;
    if (!(laws.pitch.theta_cmd.max > laws.pitch.theta_cmd.min))
      tc.fail("max_deg", text_of(laws.pitch.theta_cmd.max / kRadPerDeg), "a value above min_deg");
    laws.pitch.theta_cmd.rate_max_per_s =
        tc.positive_at_most("rate_max_degps", kMaxCommandRateDegps) * kRadPerDeg;
  }

  const auto speed = root.map("speed");
  speed.allow_only(
      {"k_v_rad_per_mps", "k_v_i_rad_per_m", "integrator_limit_deg", "veas_ref_rate_max_mps2"});
  laws.speed.k_v_rad_per_mps = gain(speed, "k_v_rad_per_mps");
  laws.speed.k_v_i_rad_per_m = gain(speed, "k_v_i_rad_per_m");
  laws.speed.integrator_limit_rad =
      speed.positive_at_most("integrator_limit_deg", kMaxIntegratorLimitDeg) * kRadPerDeg;
  laws.speed.veas_ref_rate_max_mps2 =
      speed.positive_at_most("veas_ref_rate_max_mps2", kMaxReferenceRateMps2);

  const auto climb = root.map("climb");
  climb.allow_only(
      {"k_hdot_per_mps", "k_hdot_i_per_m", "k_theta_rad_per_mps", "climb_rate_ref_rate_max_mps2"});
  laws.climb.k_hdot_per_mps = gain(climb, "k_hdot_per_mps");
  laws.climb.k_hdot_i_per_m = gain(climb, "k_hdot_i_per_m");
  laws.climb.k_theta_rad_per_mps = gain(climb, "k_theta_rad_per_mps");
  laws.climb.climb_rate_ref_rate_max_mps2 =
      climb.positive_at_most("climb_rate_ref_rate_max_mps2", kMaxReferenceRateMps2);

  const auto roll = root.map("roll");
  roll.allow_only({"k_phi", "k_phi_i_per_s", "k_p_s", "integrator_limit_deg", "phi_cmd"});
  laws.roll.k_phi = gain(roll, "k_phi");
  laws.roll.k_phi_i_per_s = gain(roll, "k_phi_i_per_s");
  laws.roll.k_p_s = gain(roll, "k_p_s");
  laws.roll.integrator_limit_rad =
      roll.positive_at_most("integrator_limit_deg", kMaxIntegratorLimitDeg) * kRadPerDeg;
  {
    const auto pc = roll.map("phi_cmd");
    pc.allow_only({"max_deg", "rate_max_degps"});
    laws.roll.phi_cmd.max = pc.number_in("max_deg", 0.0, 60.0) * kRadPerDeg;
    laws.roll.phi_cmd.min = -laws.roll.phi_cmd.max;
    laws.roll.phi_cmd.rate_max_per_s =
        pc.positive_at_most("rate_max_degps", kMaxCommandRateDegps) * kRadPerDeg;
  }

  const auto yaw = root.map("yaw_damper");
  yaw.allow_only({"k_r_s", "washout"});
  laws.yaw_damper.k_r_s = gain(yaw, "k_r_s");
  {
    const auto w = yaw.map("washout");
    laws.yaw_damper.washout = read_filter(w, fs);
    if (laws.yaw_damper.washout.type != FilterType::kWashout)
      w.fail("type", w.text("type"), "washout (the yaw damper must not oppose steady turns)");
  }

  // Loop gains whose products are rates must be slow enough for the sample rate.
  check_sample_rate_against(pitch, "k_theta_i_per_s", laws.pitch.k_theta_i_per_s,
                            laws.sample_rate_hz);
  check_sample_rate_against(roll, "k_phi_i_per_s", laws.roll.k_phi_i_per_s, laws.sample_rate_hz);

  const double t = laws.sample_period_s;
  laws.discrete.veas = discretize(laws.filters.veas, t);
  laws.discrete.climb_rate = discretize(laws.filters.climb_rate, t);
  laws.discrete.pitch_rate = discretize(laws.filters.pitch_rate, t);
  laws.discrete.roll_rate = discretize(laws.filters.roll_rate, t);
  laws.discrete.yaw_rate = discretize(laws.filters.yaw_rate, t);
  laws.discrete.washout = discretize(laws.yaw_damper.washout, t);
  return laws;
}

ControlLaws load_control_laws_file(const std::string& path, const Overrides& overrides) {
  YAML::Node doc = load_yaml_file(path);
  apply_overrides(doc, overrides, path);
  return load_control_laws(YamlMap(doc, path));
}

}  // namespace hale::fcs
