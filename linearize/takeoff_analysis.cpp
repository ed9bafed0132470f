#include "linearize/takeoff_analysis.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/timing.hpp"
#include "linearize/export.hpp"
#include "linearize/mirror_lags.hpp"
#include "linearize/modal_analysis.hpp"
#include "models/atmosphere.hpp"
#include "sim/trim.hpp"

namespace hale::linearize {
namespace {

nlohmann::json modes_json(const std::vector<ModeInfo>& modes, const models::ModalModel& structure) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : modes) {
    nlohmann::json j = {{"real_per_s", m.eigenvalue.real()},
                        {"imag_radps", m.eigenvalue.imag()},
                        {"natural_frequency_hz", m.natural_frequency_hz},
                        {"damping_ratio", m.damping_ratio},
                        {"label", m.label},
                        {"participation", m.participation}};
    // The structural (in-vacuo) frequency of the same mode, as `hale modes` lists it.
    for (int i = 0; i < structure.mode_count(); ++i)
      if (structure.labels()[static_cast<std::size_t>(i)] == m.label)
        j["structural_frequency_hz"] = structure.frequencies_hz()(i);
    out.push_back(j);
  }
  return out;
}

// The aircraft with its derivative factors at 1 (the trajectory of reference_trajectory).
std::shared_ptr<const models::Aircraft> with_unit_derivative_factors(
    const models::Aircraft& aircraft) {
  auto copy = std::make_shared<models::Aircraft>(aircraft);
  copy->uncertainty.cm_alpha = 1.0;
  copy->uncertainty.cm_q = 1.0;
  copy->uncertainty.cl_alpha = 1.0;
  return copy;
}

// The channel of a covered factor about the plant of `scenario`, scaled by the dynamic pressure
// of its take-off EAS.
ParameterChannel parameter_channel(const ParameterRange& range, const sim::Scenario& scenario,
                                   const sim::TrimResult& trim) {
  ParameterChannel c;
  c.factor = range.factor;
  c.flown = factor_value(scenario.aircraft->uncertainty, range.factor);
  c.center = 0.5 * (range.low + range.high);
  c.half_range = 0.5 * (range.high - range.low);
  const auto& ref = scenario.aircraft->reference;
  const double qs =
      0.5 * models::kSeaLevelDensityKgpm3 * scenario.veas_mps * scenario.veas_mps * ref.area_m2;
  switch (range.factor) {
    case DerivativeFactor::kCmAlpha:
      c.derivative_per_rad = trim.cm_alpha_per_rad;
      c.load_scale = qs * ref.chord_m;
      break;
    case DerivativeFactor::kCmQ:
      c.derivative_per_rad = trim.cm_q_per_rad;
      c.load_scale = qs * ref.chord_m;
      break;
    case DerivativeFactor::kClAlpha:
      c.derivative_per_rad = trim.cl_alpha_per_rad;
      c.load_scale = qs;
      break;
  }
  return c;
}

}  // namespace

std::string reduction_method_name(ReductionMethod method) {
  switch (method) {
    case ReductionMethod::kPhysicalGroups:
      return "groups";
    case ReductionMethod::kBalancedResidualised:
      return "balanced";
    case ReductionMethod::kBalancedTruncated:
      return "balanced-truncated";
  }
  return "";
}

ReductionMethod reduction_method(const std::string& name, const std::string& key) {
  for (ReductionMethod m :
       {ReductionMethod::kPhysicalGroups, ReductionMethod::kBalancedResidualised,
        ReductionMethod::kBalancedTruncated})
    if (reduction_method_name(m) == name) return m;
  throw InputError("hale linearize", key, name, "groups, balanced or balanced-truncated");
}

TakeoffAnalysis analyse_takeoff(const sim::Scenario& sc, const TakeoffAnalysisSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  TakeoffAnalysis r;
  if (!sc.laws) {
    r.reason = "the scenario " + sc.file + " flies without flight-control laws (fcs: none)";
    return r;
  }
  r.t0_s = sc.on_trailer ? sc.release_s : 0.0;
  r.tf_s = sc.end_s;
  r.grid = uniform_grid(r.t0_s, r.tf_s, settings.grid_s);
  r.wind = wind_scaling(sc, settings.wind);
  sim::Scenario flown = sc;
  if (settings.reference_trajectory) flown.aircraft = with_unit_derivative_factors(*sc.aircraft);
  r.nominal = fly_nominal(flown);
  if (!r.nominal.ok) {
    r.reason = r.nominal.reason;
    return r;
  }
  const sim::TrimResult& trim = r.nominal.result.trim;
  std::optional<models::DerivativeIncrements> model_increments;
  if (settings.reference_trajectory)
    model_increments = sim::derivative_increments(trim, sc.aircraft->uncertainty);
  const sim::Dynamics dyn(sc.aircraft);
  const NominalTrajectory trajectory(dyn, r.nominal.result, model_increments);
  for (const ParameterRange& range : settings.parameters)
    r.parameters.push_back(parameter_channel(range, sc, trim));

  const auto lin_start = std::chrono::steady_clock::now();
  JacobianOptions jacobian = settings.jacobian;
  jacobian.parameter_channels = !r.parameters.empty();
  r.plant = linearize_along(dyn, trajectory, r.grid, jacobian);
  if (!r.plant.ok) {
    r.reason = r.plant.reason;
    return r;
  }
  const MirrorLags mirror = mirror_lags(*sc.aircraft, dyn.layout());
  for (auto& p : r.plant.points) {
    to_mirror_coordinates(p, mirror);
    const RoundOffReport rep = remove_round_off(p, settings.round_off_ratio);
    r.round_off.entries_cleared += rep.entries_cleared;
    r.round_off.largest_cleared = std::max(r.round_off.largest_cleared, rep.largest_cleared);
    r.round_off.smallest_kept = std::min(r.round_off.smallest_kept, rep.smallest_kept);
  }
  r.linearisation_s = seconds_since(lin_start);

  r.law = fcs::continuous_law(*sc.laws, sc.mode, sc.climb_rate_ref_mps.has_value());
  LoopOptions lo;
  lo.elevator = ElevatorLoop::kDiskLft;
  lo.wind_scale = 1.0;  // d in m/s; the problem's disturbance_norm bounds it
  lo.wind_direction_e = r.wind.channel_direction_e;
  lo.wind_input_name = r.wind.channel_name;
  lo.extra_sensor_delay_s = settings.extra_sensor_delay_s;
  lo.parameters = r.parameters;
  r.loop_full.time_s = r.grid;
  for (const auto& p : r.plant.points)
    r.loop_full.models.push_back(analysis_loop(p.model, r.law, sc.aircraft->sensors, lo));

  std::vector<const StateSpace*> ptrs;
  for (const auto& m : r.loop_full.models) ptrs.push_back(&m);
  const std::vector<int> kept = structurally_needed_states(ptrs);
  std::vector<bool> is_kept(static_cast<std::size_t>(r.loop_full.models.front().nx()), false);
  for (int i : kept) is_kept[static_cast<std::size_t>(i)] = true;
  for (std::size_t i = 0; i < is_kept.size(); ++i)
    if (!is_kept[i]) r.removed_states.push_back(r.loop_full.models.front().state_names[i]);
  r.loop.time_s = r.grid;
  for (const auto& m : r.loop_full.models) r.loop.models.push_back(m.keep_states(kept));

  const int n = r.loop.models.front().nx();
  const int d_in = r.loop.models.front().input(r.wind.channel_name);
  const int w_in = r.loop.models.front().input(loop_channel::kW);
  const int e_out = r.loop.models.front().output(loop_channel::kE);
  std::optional<GainEnvelope> full_envelope;  // of [w; d] to e, where the lag shapes made it
  if (settings.order > 0 && settings.order < n) {
    if (dyn.layout().aero_lag_count() > 0) {
      full_envelope = gain_envelope(to_ltv_system(r.loop), {w_in, d_in}, {e_out}, r.t0_s, r.tf_s);
      if (!full_envelope->ok) {
        r.reason = "lag shapes: " + full_envelope->reason;
        return r;
      }
      r.lag_shapes = lag_shapes(r.loop, full_envelope->gramian_integral, settings.lag_shape_energy);
    }
    const LtvModel shaped = project_lag_shapes(r.loop, r.lag_shapes);
    r.plan.requested_order = settings.order;
    if (settings.reduction == ReductionMethod::kPhysicalGroups) {
      r.plan = plan_reduction(shaped, settings.order);
      r.reduced = residualise(shaped, r.plan);
    } else {
      // Balanced for what the IQC problem uses: every input (the disk's and the parameters' w,
      // the wind d), e at T and the v outputs to the uncertainty over the horizon.
      const StateSpace& m0 = shaped.models.front();
      BalancedReductionRequest q;
      for (int j = 0; j < m0.nu(); ++j) q.inputs.push_back(j);
      q.final_outputs = {e_out};
      for (int i = 0; i < m0.ny(); ++i)
        if (i != e_out) q.running_outputs.push_back(i);
      q.t0_s = r.t0_s;
      q.tf_s = r.tf_s;
      q.order = std::min(settings.order, m0.nx());
      q.running_weight = settings.balanced_v_weight;
      q.elimination = settings.reduction == ReductionMethod::kBalancedTruncated
                          ? BalancedElimination::kTruncate
                          : BalancedElimination::kResidualise;
      r.balanced = balanced_reduction(shaped, q);
      if (!r.balanced.ok) {
        r.reason = "balanced reduction: " + r.balanced.reason;
        return r;
      }
      r.reduced = r.balanced.model;
    }
    r.plan.achieved_order = r.reduced.models.front().nx();
  } else {
    r.plan.requested_order = settings.order;
    for (int i = 0; i < n; ++i) r.plan.slow.push_back(i);
    r.plan.achieved_order = n;
    r.reduced = r.loop;
  }

  r.nominal_gain = final_time_gain(to_ltv_system(r.reduced), {d_in}, {e_out}, r.t0_s, r.tf_s);
  r.nominal_gain_full = r.nominal_gain;  // the same model unless it was reduced (below)
  if (r.reduced.models.front().nx() < n) {
    // The full model's and the error's envelopes for d and for w from one integration of the
    // error system each, run side by side; those of [w; d] are their sums (Gramians add over
    // input columns), the full model's the lag shapes' where they made it.
    const iqc::LtvSystem error_sys = to_ltv_system(error_system(r.loop, r.reduced));
    const std::array<int, 2> inputs = {d_in, w_in};
    std::array<ErrorEnvelopes, 2> env;
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < 2; ++k) {
      const auto i = static_cast<std::size_t>(k);
      env[i] = error_envelopes(error_sys, n, {inputs[i]}, {e_out}, r.t0_s, r.tf_s);
    }
    const GainEnvelope& full_d = env[0].full;
    r.reduction =
        reduction_error(full_envelope ? *full_envelope : envelope_of_both(full_d, env[1].full),
                        envelope_of_both(env[0].error, env[1].error));
    r.reduction_d = reduction_error(full_d, env[0].error);
    r.reduction_w = reduction_error(env[1].full, env[1].error);
    // The full model's nominal gain is its d Gramian's final value (the adjoint of a model of a
    // hundred states or more costs seconds, the Gramian is integrated anyway).
    r.nominal_gain_full = GainResult{full_d.ok, full_d.reason, full_d.final_gain};
    const int v_out = r.loop.models.front().output(loop_channel::kV);
    const std::size_t last = r.grid.size() - 1;
    const std::array<std::size_t, 3> frozen_at = {0, last / 2, last};
    std::array<double, 3> frozen{};
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < 3; ++k) {
      const std::size_t g = frozen_at[static_cast<std::size_t>(k)];
      frozen[static_cast<std::size_t>(k)] =
          frozen_relative_error(r.loop.models[g], r.reduced.models[g], w_in, v_out);
    }
    r.v_error_frozen = *std::max_element(frozen.begin(), frozen.end());
  }
  for (const GainResult* g : {&r.nominal_gain, &r.nominal_gain_full})
    if (!g->ok) {
      r.reason = "nominal gain: " + g->reason;
      return r;
    }
  for (const ReductionError* e : {&r.reduction, &r.reduction_d, &r.reduction_w})
    if (!e->ok) {
      r.reason = "reduction error: " + e->reason;
      return r;
    }
  r.ok = true;
  r.total_s = seconds_since(start);
  return r;
}

nlohmann::json summary_json(const TakeoffAnalysis& a, const TakeoffAnalysisSettings& s) {
  nlohmann::json j;
  j["ok"] = a.ok;
  if (!a.ok) j["reason"] = a.reason;
  j["scenario"] = a.nominal.scenario.file;
  j["horizon_s"] = {a.t0_s, a.tf_s};
  j["grid_s"] = s.grid_s;
  j["grid_points"] = a.grid.size();
  if (!a.ok) return j;
  const auto& h = a.nominal.result;
  const int hc = h.channel("altitude_m");
  if (hc >= 0 && h.history.rows() > 0)
    j["nominal_final_altitude_m"] = h.history(h.history.rows() - 1, hc);
  j["wind"] = {
      {"energy_m3ps2", a.wind.energy_m3ps2},
      {"energy_source", a.wind.energy_source},
      {"airspeed_mps", a.wind.airspeed_mps},
      {"airspeed_source", a.wind.airspeed_source},
      {"l2_norm_mps_sqrt_s", a.wind.l2_norm},
      {"direction_ned", {a.wind.direction_e.x(), a.wind.direction_e.y(), a.wind.direction_e.z()}}};
  j["jacobian"] = {{"method", "central differences"},
                   {"step_ratio", s.jacobian.step_ratio},
                   {"round_off_entries_cleared", a.round_off.entries_cleared},
                   {"largest_cleared_relative", a.round_off.largest_cleared},
                   {"smallest_kept_relative", a.round_off.smallest_kept}};
  j["states"] = {{"plant", a.plant.points.front().model.nx()},
                 {"closed_loop", a.loop_full.models.front().nx()},
                 {"analysis_channels_need", a.loop.models.front().nx()},
                 {"reduced", a.reduced.models.front().nx()}};
  j["removed_states"] = a.removed_states;
  const auto channel_error = [](const ReductionError& e) {
    return nlohmann::json{{"error_envelope_m", e.error_envelope},
                          {"error_final_m", e.error_final},
                          {"full_envelope_m", e.full_envelope},
                          {"full_final_m", e.full_final},
                          {"relative_final", e.relative_final}};
  };
  j["reduction"] = {{"method", reduction_method_name(s.reduction)},
                    {"requested_order", a.plan.requested_order},
                    {"order", a.plan.achieved_order},
                    {"residualised_groups", a.plan.residualised_groups},
                    {"per_unit_l2_input",
                     "m of e per unit L2 norm of the input (rad*sqrt(s) for w, "
                     "m/s*sqrt(s) for d)"},
                    {"w_and_d_to_e", channel_error(a.reduction)},
                    {"d_to_e", channel_error(a.reduction_d)},
                    {"w_to_e", channel_error(a.reduction_w)},
                    {"w_to_v_frozen_relative_hinf", a.v_error_frozen}};
  if (a.balanced.coordinates.singular_values.size() > 0) {
    const Eigen::VectorXd& hsv = a.balanced.coordinates.singular_values;
    j["reduction"]["balanced"] = {
        {"physical_states", a.balanced.physical_states},
        {"kept_coordinates", a.balanced.coordinates.kept},
        {"singular_values", std::vector<double>(hsv.data(), hsv.data() + hsv.size())},
        {"grid_times_unstable_where_full_is_stable", a.balanced.grid_times_unstable}};
  }
  if (!a.lag_shapes.empty()) {
    nlohmann::json shapes = nlohmann::json::array();
    for (const LagShapes& g : a.lag_shapes)
      shapes.push_back(
          {{"group", g.group},
           {"states", g.states.size()},
           {"kept_shapes", g.kept},
           {"energy", std::vector<double>(g.energy.data(), g.energy.data() + g.energy.size())}});
    j["reduction"]["lag_shapes"] = shapes;
  }
  j["nominal_gain"] = {{"analysis_model_m_per_unit_d", a.nominal_gain.gain},
                       {"unreduced_m_per_unit_d", a.nominal_gain_full.gain},
                       {"bound_m", a.nominal_gain.gain * a.wind.l2_norm},
                       {"method", "Gramian value sqrt(C W(T) C') by the adjoint"}};
  j["wind"]["channel"] = a.wind.channel_name;
  j["parameter_channels"] = nlohmann::json::array();
  for (const ParameterChannel& c : a.parameters)
    j["parameter_channels"].push_back(
        {{"key", std::string("aircraft.uncertainty.") + factor_name(c.factor) + "_factor"},
         {"low", c.center - c.half_range},
         {"high", c.center + c.half_range},
         {"flown", c.flown},
         {"derivative_per_rad", c.derivative_per_rad},
         {"load_scale", c.load_scale},
         {"w", parameter_w_names(c)},
         {"v", parameter_v_names(c)}});
  j["reference_trajectory"] = s.reference_trajectory;
  const auto& structure = a.nominal.scenario.aircraft->structure;
  j["modes_at_release"] = {
      {"open_loop_plant",
       modes_json(modal_analysis(a.plant.points.front().model, structure.labels()), structure)},
      {"closed_loop",
       modes_json(modal_analysis(a.loop.models.front(), structure.labels()), structure)}};
  j["timing_s"] = {{"linearisation", a.linearisation_s}, {"total", a.total_s}};
  return j;
}

void write_takeoff_analysis(const TakeoffAnalysis& a, const TakeoffAnalysisSettings& s,
                            const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(dir, "--out", dir, "a folder that can be created (" + ec.message() + ")");
  const std::string base = dir + "/";
  write_text_file(base + "summary.json", summary_json(a, s).dump(2) + "\n");
  if (!a.ok) return;
  write_plant_file(base + "plant.mat", a.grid, a.plant);
  write_system_file(base + "analysis.mat", a.reduced);
  ProblemFileContent p;
  p.system_file = "analysis.mat";
  p.t0_s = a.t0_s;
  p.tf_s = a.tf_s;
  p.bound = s.bound;
  p.disturbance_norm = a.wind.l2_norm;
  const StateSpace& model = a.reduced.models.front();
  const auto joined = [](const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
  };
  for (const ParameterChannel& c : a.parameters) {
    std::ostringstream comment;
    comment << "aircraft.uncertainty." << factor_name(c.factor) << "_factor in ["
            << c.center - c.half_range << ", " << c.center + c.half_range << "]";
    p.parameters.push_back({factor_channel_count(c.factor), comment.str()});
  }
  p.parameter_basis_order = s.parameter_basis_order;
  p.header = {
      "Takeoff analysis interconnection (reference paper Fig. 6), written by hale linearize",
      "from " + a.nominal.scenario.file + ": inputs [" + joined(model.input_names) + "],",
      "outputs [" + joined(model.output_names) + "].",
      "disturbance_norm: the L2 norm of a gust of energy " + std::to_string(a.wind.energy_m3ps2) +
          " m^3/s^2 met at " + std::to_string(a.wind.airspeed_mps) + " m/s (models::gust_l2_norm).",
      "Nominal gain (Gramian value): " + std::to_string(a.nominal_gain.gain) +
          " m per unit d, bound " + std::to_string(a.nominal_gain.gain * a.wind.l2_norm) + " m."};
  write_problem_file(base + "problem.yaml", p);
}

}  // namespace hale::linearize
