// linearize and margins: what `hale linearize` and `hale margins` call.
#include <memory>
#include <optional>
#include <pybind11/stl.h>

#include "cli/app/requests.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "linearize/elevator_margins.hpp"
#include "linearize/ltv_model.hpp"
#include "linearize/takeoff_analysis.hpp"
#include "python/bindings.hpp"
#include "python/convert.hpp"
#include "sim/scenario.hpp"

namespace hale::python {
namespace {

// A scenario argument: a file (loaded with the overrides), or a Scenario already loaded.
struct ScenarioArgument {
  std::string file;
  std::shared_ptr<sim::Scenario> loaded;
  Overrides overrides;
};

ScenarioArgument scenario_argument(const py::object& scenario, const py::object& overrides) {
  ScenarioArgument a;
  if (py::isinstance<sim::Scenario>(scenario)) {
    if (!overrides.is_none())
      throw InputError("overrides", "", "given with a loaded Scenario",
                       "overrides at load_scenario, or a scenario file");
    a.loaded = scenario.cast<std::shared_ptr<sim::Scenario>>();
    a.file = a.loaded->file;
    return a;
  }
  a.file = to_path(scenario);
  a.overrides = to_overrides(overrides);
  return a;
}

sim::Scenario load(const ScenarioArgument& a) {
  return a.loaded ? *a.loaded : sim::load_scenario(a.file, a.overrides);
}

py::dict linearize(const py::object& scenario, const py::object& out, const py::object& overrides,
                   int order, const std::string& reduction, double grid_s, double bound,
                   const py::object& campaign, const py::object& gust_energy_m3ps2,
                   const py::object& gust_airspeed_mps, double extra_delay_s,
                   bool parameter_channels, bool reference_trajectory) {
  app::LinearizeRequest request;
  request.order = order;
  request.reduction = reduction;
  request.grid_s = grid_s;
  request.bound = bound;
  if (!campaign.is_none()) request.campaign_file = to_path(campaign);
  if (!gust_energy_m3ps2.is_none()) request.gust_energy_m3ps2 = gust_energy_m3ps2.cast<double>();
  if (!gust_airspeed_mps.is_none()) request.gust_airspeed_mps = gust_airspeed_mps.cast<double>();
  request.extra_delay_s = extra_delay_s;
  request.parameter_channels = parameter_channels;
  request.reference_trajectory = reference_trajectory;
  app::check_linearize_request(request);
  const ScenarioArgument arg = scenario_argument(scenario, overrides);
  std::string dir;
  if (!out.is_none()) {
    dir = to_path(out);
    prepare_output_folder(dir, "out");  // before the analysis, as hale linearize
  }
  linearize::TakeoffAnalysis a;
  linearize::TakeoffAnalysisSettings settings;
  {
    py::gil_scoped_release release;
    const sim::Scenario sc = load(arg);
    settings = app::takeoff_analysis_settings(request, arg.file, sc);
    a = linearize::analyse_takeoff(sc, settings);
    if (!dir.empty()) linearize::write_takeoff_analysis(a, settings, dir);
  }
  raise_pending_signals();
  py::dict result;
  result["ok"] = a.ok;
  result["reason"] = a.reason;
  result["summary"] = to_python(linearize::summary_json(a, settings));
  if (!dir.empty()) {
    result["out"] = dir;
    if (a.ok) result["problem_file"] = dir + "/problem.yaml";
  }
  if (!a.ok) return result;
  result["t0_s"] = a.t0_s;
  result["tf_s"] = a.tf_s;
  // The analysis model as analysis.mat holds it (the IQC engine's system, names of the first
  // point).
  result["analysis"] = system_dict(linearize::to_ltv_system(a.reduced));
  std::vector<Eigen::MatrixXd> pa, pb, pc, pd;
  for (const auto& p : a.plant.points) {
    pa.push_back(p.model.a);
    pb.push_back(p.model.b);
    pc.push_back(p.model.c);
    pd.push_back(p.model.d);
  }
  py::dict plant;
  plant["time_s"] = to_array(a.grid);
  plant["A"] = to_pages(pa);
  plant["B"] = to_pages(pb);
  plant["C"] = to_pages(pc);
  plant["D"] = to_pages(pd);
  const auto& first = a.plant.points.front().model;
  plant["state_names"] = to_list(first.state_names);
  plant["input_names"] = to_list(first.input_names);
  plant["output_names"] = to_list(first.output_names);
  result["plant"] = plant;
  py::dict wind;
  wind["channel_name"] = a.wind.channel_name;
  wind["l2_norm"] = a.wind.l2_norm;
  wind["energy_m3ps2"] = a.wind.energy_m3ps2;
  wind["airspeed_mps"] = a.wind.airspeed_mps;
  result["wind"] = wind;
  result["nominal_gain"] = a.nominal_gain.gain;
  result["nominal_bound_m"] = a.nominal_gain.gain * a.wind.l2_norm;
  return result;
}

py::dict margins(const py::object& scenario, const py::object& at_s, double extra_delay_s,
                 bool modes, const py::object& overrides) {
  app::check_margins_delay(extra_delay_s);
  const ScenarioArgument arg = scenario_argument(scenario, overrides);
  const std::optional<double> at =
      at_s.is_none() ? std::nullopt : std::optional<double>(at_s.cast<double>());
  nlohmann::json record;
  {
    py::gil_scoped_release release;
    const sim::Scenario sc = load(arg);
    const auto settings = app::elevator_margin_settings(sc, at, extra_delay_s);
    record = app::margins_json(linearize::elevator_margins(sc, settings), arg.file, modes);
  }
  raise_pending_signals();
  return to_python(record);
}

}  // namespace

void bind_linear(py::module_& m) {
  m.def("linearize", &linearize, py::arg("scenario"), py::arg("out") = py::none(),
        py::arg("overrides") = py::none(), py::arg("order") = 0, py::arg("reduction") = "groups",
        py::arg("grid_s") = 0.05, py::arg("bound") = 0.51, py::arg("campaign") = py::none(),
        py::arg("gust_energy_m3ps2") = py::none(), py::arg("gust_airspeed_mps") = py::none(),
        py::arg("extra_delay_s") = 0.0, py::arg("parameter_channels") = true,
        py::arg("reference_trajectory") = false,
        "The LTV takeoff model and the IQC analysis interconnection, as `hale linearize`. Returns "
        "a dict: ok, "
        "reason, summary, t0_s, tf_s, analysis and plant (time_s, A, B, C, D as (N, rows, cols) "
        "arrays, names), "
        "wind, nominal_gain; with out, the files plant.mat, analysis.mat, problem.yaml, "
        "summary.json.");
  m.def("margins", &margins, py::arg("scenario"), py::arg("at_s") = py::none(),
        py::arg("extra_delay_s") = 0.0, py::arg("modes") = false, py::arg("overrides") = py::none(),
        "Classical and disk margins at the elevator input, as `hale margins --json` (at trim, or "
        "at time at_s "
        "of the nominal run).");
}

}  // namespace hale::python
