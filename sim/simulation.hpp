#pragma once
// Runs a scenario closed-loop: sensors are sampled at the flight-control rate (integer ticks),
// delayed and corrupted by noise, the FCS computes commands held over the sample (zero-order
// hold), CVODE integrates the aircraft to the next tick. Events (release, gust start) fall on
// ticks and restart the integrator. A run ends at end_s, or early with a status and a reason.
//
// With scenario.elevator_disk, the element G = (1 + Delta) / (1 - Delta) sits between the FCS
// and the elevator actuator and acts on the deviation of the command from the nominal run's
// command (sim/elevator_disk.hpp): at tick k, e_k = u_k - ref_k and the actuator receives
// ref_k + y(t), y = G e. The linear analysis perturbs about the nominal trajectory, so without
// wind the run equals the nominal run exactly and the rotation manoeuvre is not perturbed. Such a
// run adds the channel "elevator_disk_input_deg" (ref_k + y(t_k)) and an event at t = 0.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "sim/cvode_integrator.hpp"
#include "sim/scenario.hpp"
#include "sim/trim.hpp"

namespace hale::sim {

enum class RunStatus { kOk, kGroundContact, kDiverged, kSolverError, kTrimFailed };
const char* to_string(RunStatus status);

struct SimulationEvent {
  double time_s = 0.0;
  std::string name;
  std::string detail;
};

struct SimulationResult {
  RunStatus status = RunStatus::kOk;
  std::string reason;  // empty when ok
  double end_time_s = 0.0;
  TrimResult trim;
  std::vector<SimulationEvent> events;
  std::vector<std::string> channels;  // names with units, e.g. "altitude_m"
  Eigen::MatrixXd history;            // rows: output samples, columns: channels
  IntegratorStats solver;
  double wall_time_s = 0.0;
  // With SimulationOptions::record_states: the full state and the held commands at every output
  // sample (for linearisation along the trajectory; with an elevator disk, the elevator command
  // the actuator receives at the sample).
  std::vector<double> state_times_s;
  std::vector<Eigen::VectorXd> states;
  std::vector<ControlInputs> inputs;
  double gust_amplitude_mps = 0.0;
  double min_altitude_after_release_m = 0.0;

  [[nodiscard]] int channel(const std::string& name) const;  // -1 if absent
  [[nodiscard]] Eigen::VectorXd column(const std::string& name) const;
};

struct SimulationOptions {
  bool record_history = true;
  bool record_states = false;
};

// Throws InputError for an elevator disk without flight-control laws or an invalid Delta.
SimulationResult simulate(const Scenario& scenario, const SimulationOptions& options = {});

// The FCS elevator command [rad] at every tick 0..end_tick of the scenario flown with the wind
// disabled and without the elevator disk (sensor noise as in the scenario, so that a calm run with
// the element sees e = 0 exactly). Shorter if that run ends early; the element then holds the
// last entry. Share it through ElevatorDisk::reference_command_rad across runs of one scenario.
std::vector<double> nominal_elevator_commands(const Scenario& scenario);

}  // namespace hale::sim
