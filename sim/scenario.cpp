#include "sim/scenario.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "common/error.hpp"
#include "sim/trim.hpp"

namespace hale::sim {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

void read_wind(const YamlMap& top, Scenario& s) {
  if (!top.has("wind")) return;
  const YamlMap w = top.map("wind");
  w.allow_only({"enabled", "gust", "turbulence", "series"});
  s.wind.enabled = w.flag("enabled", true);
  if (w.has("gust")) s.wind.gust = models::load_gust(w.map("gust"));
  if (w.has("turbulence")) {
    auto t = models::load_turbulence(w.map("turbulence"));
    s.wind.turbulence = t;
  }
  if (w.has("series")) {
    s.wind.series_file = w.file_path("series");
    s.wind.series = models::load_wind_series(s.wind.series_file);
  }
}

void read_solver(const YamlMap& top, Scenario& s) {
  if (!top.has("solver")) return;
  const YamlMap m = top.map("solver");
  m.allow_only({"method", "relative_tolerance", "absolute_tolerance", "reinitialise_each_sample",
                "max_step_s", "tolerance_scaling"});
  const std::string method = m.choice("method", {"adams", "bdf", "runge_kutta"}, "adams");
  s.solver.method = method == "bdf"           ? IntegrationMethod::kBdf
                    : method == "runge_kutta" ? IntegrationMethod::kRungeKutta
                                              : IntegrationMethod::kAdams;
  s.solver.relative_tolerance =
      m.number_in("relative_tolerance", 1e-12, 1e-2, s.solver.relative_tolerance);
  s.solver.absolute_tolerance =
      m.number_in("absolute_tolerance", 1e-14, 1e-2, s.solver.absolute_tolerance);
  s.solver.max_step_s = m.number_in("max_step_s", 0.0, 10.0, 0.0);
  s.reinitialise_each_sample = m.flag("reinitialise_each_sample", true);
  s.scale_tolerances_by_state =
      m.choice("tolerance_scaling", {"state", "none"}, "state") == "state";
}

Scenario read_settings(const std::string& path, YAML::Node root) {
  const YamlMap top(root, path);
  top.allow_only({"aircraft", "fcs", "initial", "timeline", "mode", "veas_ref_mps",
                  "climb_rate_ref_mps", "wind", "sensors", "solver", "output", "envelope",
                  "elevator_disk"});
  Scenario s;
  s.file = path;
  const YamlMap init = top.map("initial");
  init.allow_only({"veas_mps", "altitude_m", "gamma_deg", "on_trailer"});
  s.veas_mps = init.number_in("veas_mps", kMinVeasMps, kMaxVeasMps);
  s.altitude_m = init.number_in("altitude_m", kMinAltitudeM, kMaxAltitudeM);
  s.gamma_rad = init.number_in("gamma_deg", -kMaxAbsGammaDeg, kMaxAbsGammaDeg, 0.0) * kDeg;
  s.on_trailer = init.flag("on_trailer", false);

  const YamlMap tl = top.map("timeline");
  tl.allow_only({"release_s", "end_s", "rotation", "throttle"});
  s.end_s = tl.number_in("end_s", 0.01, 3600.0);
  s.release_s = tl.number_in("release_s", 0.0, s.end_s, 0.0);
  if (s.on_trailer && !tl.has("release_s"))
    tl.fail("release_s", "<missing>", "a release time for a start on the trailer");
  if (tl.has("rotation")) {
    const YamlMap r = tl.map("rotation");
    r.allow_only({"time_s", "pitch_deg"});
    s.rotation = {true, r.number_in("time_s", 0.0, s.end_s),
                  r.number_in("pitch_deg", -20.0, 30.0) * kDeg};
  }
  if (tl.has("throttle")) {
    const YamlMap t = tl.map("throttle");
    t.allow_only({"start_s", "end_s", "target"});
    s.throttle.enabled = true;
    s.throttle.start_s = t.number_in("start_s", 0.0, s.end_s);
    s.throttle.end_s = t.number_in("end_s", s.throttle.start_s, s.end_s);
    s.throttle.target = t.number_in("target", 0.0, 1.0);
  }
  if (top.has("mode")) {
    const std::string m = top.choice("mode", {"manual", "augmented", "flight_path", "managed"});
    s.mode = fcs::parse_mode(m, path, "mode");
  }
  s.veas_ref_mps = top.number_in("veas_ref_mps", kMinVeasMps, kMaxVeasMps, s.veas_mps);
  if (top.has("climb_rate_ref_mps"))
    s.climb_rate_ref_mps = top.number_in("climb_rate_ref_mps", -20.0, 20.0);
  read_wind(top, s);
  if (top.has("sensors")) {
    const YamlMap m = top.map("sensors");
    m.allow_only({"noise", "seed", "run_index"});
    s.sensor_noise = m.flag("noise", true);
    // Any int >= 0: a negative one would wrap around in the unsigned stream derivation.
    const auto seed_or_index = [&](const char* key, int fallback) {
      const int v = m.integer(key, fallback);
      if (v < 0)
        m.fail(key, std::to_string(v),
               "an integer in [0, " + std::to_string(std::numeric_limits<int>::max()) + "]");
      return static_cast<std::uint64_t>(v);
    };
    s.seed = seed_or_index("seed", 1);
    s.run_index = seed_or_index("run_index", 0);
  }
  read_solver(top, s);
  if (top.has("output")) {
    const YamlMap m = top.map("output");
    m.allow_only({"decimation", "sample_period_s"});
    constexpr int kMaxDecimation = 100000;
    s.output_decimation = m.integer("decimation", 1);
    if (s.output_decimation < 1 || s.output_decimation > kMaxDecimation)
      m.fail("decimation", std::to_string(s.output_decimation),
             "an integer in [1, " + std::to_string(kMaxDecimation) + "]");
    s.sample_period_s = m.number_in("sample_period_s", 1e-4, 1.0, s.sample_period_s);
  }
  if (top.has("envelope")) {
    const YamlMap m = top.map("envelope");
    m.allow_only({"max_alpha_deg", "max_airspeed_mps"});
    s.max_alpha_rad = m.number_in("max_alpha_deg", 1.0, 90.0, s.max_alpha_rad / kDeg) * kDeg;
    s.max_airspeed_mps = m.number_in("max_airspeed_mps", 1.0, 1000.0, s.max_airspeed_mps);
  }
  if (top.has("elevator_disk")) s.elevator_disk = load_elevator_disk(top.map("elevator_disk"));
  if (s.wind.turbulence) {
    // The turbulence time series covers the run at the take-off airspeed.
    auto& t = *s.wind.turbulence;
    if (t.airspeed_mps <= 0.0) t.airspeed_mps = s.veas_mps;
    if (t.duration_s <= 0.0) t.duration_s = s.end_s - t.start_time_s;
  }
  return s;
}

std::string referenced(const std::string& path, const YAML::Node& root, const char* key) {
  const YamlMap top(root, path);
  return top.file_path(key);
}
// The laws protect their integrators against the surface envelope they are given; an envelope
// wider than the servo's lets an integrator wind up against a stop the laws do not know of.
void check_envelope_within_actuators(const fcs::ControlLaws& laws, const models::Aircraft& ac) {
  constexpr double kSlackRad = 1e-9;
  const struct {
    const char* name;
    const fcs::CommandLimits& limits;
    models::Control surface;
  } surfaces[] = {{"elevator", laws.elevator, models::Control::kElevator},
                  {"aileron", laws.aileron, models::Control::kAileron},
                  {"rudder", laws.rudder, models::Control::kRudder}};
  for (const auto& s : surfaces) {
    const auto& servo = ac.actuators[static_cast<std::size_t>(s.surface)];
    const auto check = [&](const char* key, double law, double servo_value, bool law_below) {
      if (law_below ? law <= servo_value + kSlackRad : law >= servo_value - kSlackRad) return;
      std::ostringstream got, expected;
      got << law / kDeg;
      expected << (law_below ? "at most " : "at least ") << servo_value / kDeg
               << " (the aircraft's actuator data; the laws' envelope must lie within the servo's)";
      throw InputError(laws.file, std::string("surfaces.") + s.name + "." + key, got.str(),
                       expected.str());
    };
    check("min_deg", s.limits.min, servo.min_rad, false);
    check("max_deg", s.limits.max, servo.max_rad, true);
    check("rate_max_degps", s.limits.rate_max_per_s, servo.rate_limit_radps, true);
  }
}

}  // namespace

Scenario load_scenario_with(const std::string& path, const Overrides& scenario_overrides,
                            std::shared_ptr<const models::Aircraft> aircraft,
                            std::shared_ptr<const fcs::ControlLaws> laws) {
  YAML::Node root = load_yaml_file(path);
  apply_overrides(root, scenario_overrides, path);
  Scenario s = read_settings(path, root);
  s.aircraft = std::move(aircraft);
  s.laws = std::move(laws);
  if (s.laws) s.sample_period_s = s.laws->sample_period_s;
  if (s.laws && s.aircraft) check_envelope_within_actuators(*s.laws, *s.aircraft);
  if (s.elevator_disk && !s.laws)
    throw InputError(
        path, "elevator_disk", "<map>",
        "flight-control laws (with fcs: none there is no elevator command to perturb)");
  return s;
}

void check_override_documents(const Overrides& overrides) {
  for (const auto& o : overrides) {
    const auto head = o.path.substr(0, o.path.find('.'));
    if (head != "scenario" && head != "aircraft" && head != "fcs")
      throw InputError("--set", o.path, o.value,
                       "a path starting with scenario., aircraft. or fcs.");
  }
}

Scenario load_scenario(const std::string& path, const Overrides& overrides) {
  check_override_documents(overrides);
  YAML::Node root = load_yaml_file(path);
  const Overrides own = overrides_with_prefix(overrides, "scenario");
  apply_overrides(root, own, path);
  const auto aircraft = models::load_aircraft(referenced(path, root, "aircraft"),
                                              overrides_with_prefix(overrides, "aircraft"));
  std::shared_ptr<const fcs::ControlLaws> laws;
  const YamlMap top(root, path);
  if (top.text("fcs") != "none")
    laws = std::make_shared<const fcs::ControlLaws>(
        fcs::load_control_laws_file(top.file_path("fcs"), overrides_with_prefix(overrides, "fcs")));
  else if (!overrides_with_prefix(overrides, "fcs").empty())
    throw InputError(path, "fcs", "none", "flight-control laws for the fcs.* overrides");
  return load_scenario_with(path, own, aircraft, laws);
}

}  // namespace hale::sim
