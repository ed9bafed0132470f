#pragma once
// A scenario: which aircraft and flight-control laws fly what, from which initial condition, with
// which timeline, wind and solver settings. Loaded from YAML (data/scenarios/*.yaml); every data
// value of the scenario, the aircraft and the laws can be overridden by path with the prefixes
// "scenario.", "aircraft." and "fcs.".
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common/yaml_access.hpp"
#include "fcs/control_laws.hpp"
#include "fcs/mode.hpp"
#include "models/aircraft.hpp"
#include "models/gust.hpp"
#include "models/turbulence.hpp"
#include "models/wind_series.hpp"
#include "sim/cvode_integrator.hpp"
#include "sim/elevator_disk.hpp"

namespace hale::sim {

struct ThrottleSchedule {
  bool enabled = false;
  double start_s = 0.0;
  double end_s = 0.0;
  double target = 0.0;  // throttle reached at end_s, ramped linearly from the trim throttle
};

struct RotationCommand {
  bool enabled = false;
  double time_s = 0.0;
  double pitch_rad = 0.0;  // attitude the pilot commands from time_s on
};

struct WindSettings {
  bool enabled = false;
  std::optional<models::GustParams> gust;
  std::optional<models::TurbulenceSettings> turbulence;
  std::optional<models::WindSeries> series;  // replayed wind (uniform over the aircraft)
  std::string series_file;
};

struct Scenario {
  std::string file;
  std::shared_ptr<const models::Aircraft> aircraft;
  std::shared_ptr<const fcs::ControlLaws> laws;  // null: controls held at trim
  // Initial condition: trim at this EAS, altitude (CG above ground) and flight-path angle.
  double veas_mps = 10.0;
  double altitude_m = 0.0;
  double gamma_rad = 0.0;
  bool on_trailer = false;  // held by the launch trailer until release_s
  double release_s = 0.0;
  double end_s = 10.0;
  ThrottleSchedule throttle;
  RotationCommand rotation;
  fcs::Mode mode = fcs::Mode::kFlightPath;
  double veas_ref_mps = 0.0;  // FLIGHT PATH speed reference (default: the trim EAS)
  std::optional<double> climb_rate_ref_mps;
  WindSettings wind;
  bool sensor_noise = true;
  std::uint64_t seed = 1;         // master seed for sensor noise and turbulence
  std::uint64_t run_index = 0;    // stream index under the master seed
  double sample_period_s = 0.02;  // without FCS; with FCS the laws' sample rate rules
  int output_decimation = 1;      // one output row every N samples
  IntegratorOptions solver;
  bool reinitialise_each_sample = true;
  // solver.tolerance_scaling: "state" gives every state its own absolute tolerance,
  // absolute_tolerance times StateLayout::tolerance_scales(); "none" one scalar for all.
  bool scale_tolerances_by_state = true;
  // Stated physical envelope: leaving it ends the run with status "diverged".
  double max_alpha_rad = 0.6;
  double max_airspeed_mps = 60.0;
  // The disk perturbation at the elevator input (sim/elevator_disk.hpp); needs laws. Absent (or
  // `elevator_disk: ~` in the file): none.
  std::optional<ElevatorDisk> elevator_disk;
};

// Throws InputError for an override whose path does not start with scenario., aircraft. or fcs.
void check_override_documents(const Overrides& overrides);

// Loads the scenario and the aircraft and laws it names, applying the overrides.
Scenario load_scenario(const std::string& path, const Overrides& overrides = {});

// Loads only the scenario settings, reusing an aircraft and laws already loaded (Monte-Carlo runs
// that change scenario values only).
Scenario load_scenario_with(const std::string& path, const Overrides& scenario_overrides,
                            std::shared_ptr<const models::Aircraft> aircraft,
                            std::shared_ptr<const fcs::ControlLaws> laws);

}  // namespace hale::sim
