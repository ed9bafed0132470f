#include "linearize/elevator_margins.hpp"

#include "common/error.hpp"
#include "fcs/continuous_law.hpp"
#include "linearize/analysis_loop.hpp"
#include "linearize/mirror_lags.hpp"
#include "linearize/structural_pruning.hpp"
#include "linearize/trajectory.hpp"
#include "sim/trim.hpp"

namespace hale::linearize {

StateSpace elevator_loop(const StateSpace& plant, const fcs::ContinuousLaw& law,
                         const models::SensorSuite& sensors, double extra_sensor_delay_s) {
  LoopOptions lo;
  lo.elevator = ElevatorLoop::kBroken;
  lo.extra_sensor_delay_s = extra_sensor_delay_s;
  StateSpace g = analysis_loop(plant, law, sensors, lo);
  const std::vector<int> kept = structurally_needed_states({&g});
  StateSpace l = g.keep_states(kept);
  // Negative feedback convention: the loop closes as u_p = u = -L u_p.
  l.c = -l.c;
  l.d = -l.d;
  l.input_names = {loop_channel::kUp};
  l.output_names = {"minus_" + std::string(loop_channel::kU)};
  return l;
}

ElevatorMargins elevator_margins(const sim::Scenario& sc, const ElevatorMarginSettings& settings) {
  ElevatorMargins out;
  if (!sc.laws) {
    out.reason = "the scenario " + sc.file + " flies without flight-control laws (fcs: none)";
    return out;
  }
  const sim::Dynamics dyn(sc.aircraft);
  OperatingPoint op;
  if (!settings.time_s) {
    const sim::TrimResult t = sim::trim(dyn, {sc.veas_mps, sc.altitude_m, sc.gamma_rad});
    if (!t.converged) {
      out.reason = "trim failed: " + t.reason;
      return out;
    }
    op.state = t.state;
    op.inputs = t.inputs;
    op.increments = t.increments;
  } else {
    const double t = *settings.time_s;
    if (t < 0.0 || t > sc.end_s)
      throw InputError(sc.file, "--at", std::to_string(t),
                       "a time in [0, " + std::to_string(sc.end_s) + "] s of the scenario");
    if (sc.on_trailer && t < sc.release_s)
      throw InputError(
          sc.file, "--at", std::to_string(t),
          "a time after the release at " + std::to_string(sc.release_s) + " s (free flight)");
    const NominalRun run = fly_nominal(sc);
    if (!run.ok) {
      out.reason = run.reason;
      return out;
    }
    if (t > run.result.state_times_s.back()) {
      out.reason = "the nominal run ended before t = " + std::to_string(t) + " s";
      return out;
    }
    op = NominalTrajectory(dyn, run.result).at(t);
    out.at_trim = false;
    out.time_s = t;
  }
  out.plant = linearize_plant(dyn, op, settings.jacobian);
  if (!out.plant.ok) {
    out.reason = out.plant.reason;
    return out;
  }
  to_mirror_coordinates(out.plant, mirror_lags(*sc.aircraft, dyn.layout()));
  remove_round_off(out.plant);
  const fcs::ContinuousLaw law =
      fcs::continuous_law(*sc.laws, sc.mode, sc.climb_rate_ref_mps.has_value());
  out.loop =
      elevator_loop(out.plant.model, law, sc.aircraft->sensors, settings.extra_sensor_delay_s);
  out.margins = loop_margins(out.loop, settings.margins);
  const auto& labels = sc.aircraft->structure.labels();
  out.plant_modes = modal_analysis(out.plant.model, labels);
  StateSpace cl = out.loop;
  cl.a = out.loop.a - out.loop.b * out.loop.c / (1.0 + out.loop.d(0, 0));
  out.closed_loop_modes = modal_analysis(cl, labels);
  out.ok = true;
  return out;
}

}  // namespace hale::linearize
