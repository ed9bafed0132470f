// load_scenario, simulate, trim, modes: what `hale sim`, `hale trim` and `hale modes` call.
#include <memory>
#include <numbers>
#include <pybind11/stl.h>

#include "cli/app/requests.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "models/aircraft.hpp"
#include "python/bindings.hpp"
#include "python/convert.hpp"
#include "sim/result_io.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "sim/trim.hpp"

namespace hale::python {
namespace {

using ScenarioPtr = std::shared_ptr<sim::Scenario>;

ScenarioPtr load(const py::handle& path, const py::handle& overrides) {
  const std::string file = to_path(path);
  const Overrides items = to_overrides(overrides);
  py::gil_scoped_release release;
  return std::make_shared<sim::Scenario>(sim::load_scenario(file, items));
}

py::dict simulation_dict(const sim::SimulationResult& r, const sim::Scenario& sc) {
  py::dict out;
  out["status"] = sim::to_string(r.status);
  out["ok"] = r.status == sim::RunStatus::kOk;
  out["reason"] = r.reason;
  out["end_time_s"] = r.end_time_s;
  out["names"] = to_list(r.channels);
  py::list units;
  py::dict channels;
  for (std::size_t c = 0; c < r.channels.size(); ++c) {
    units.append(channel_unit(r.channels[c]));
    channels[py::str(r.channels[c])] =
        to_array(Eigen::VectorXd(r.history.col(static_cast<Eigen::Index>(c))));
  }
  out["units"] = units;
  out["channels"] = channels;
  out["history"] = to_array(r.history);
  if (r.channel("time_s") >= 0) {
    out["time_s"] = channels["time_s"];
  } else {
    out["time_s"] = to_array(std::vector<double>{});
  }
  py::list events;
  for (const auto& e : r.events) {
    py::dict d;
    d["time_s"] = e.time_s;
    d["name"] = e.name;
    d["detail"] = e.detail;
    events.append(d);
  }
  out["events"] = events;
  out["summary"] = to_python(sim::summary_to_json(r, sc));
  return out;
}

py::dict simulate(const py::object& scenario, const py::object& overrides,
                  const py::object& out_dir) {
  ScenarioPtr sc;
  if (py::isinstance<sim::Scenario>(scenario)) {
    if (!overrides.is_none())
      throw InputError("simulate", "overrides", "given with a loaded Scenario",
                       "overrides at load_scenario, or a scenario file with overrides");
    sc = scenario.cast<ScenarioPtr>();
  }
  std::string out;
  if (!out_dir.is_none()) {
    out = to_path(out_dir);
    prepare_output_folder(out, "out");  // before the run, as hale sim
    for (const char* f : {"/timeseries.csv", "/summary.json"}) check_output_file(out + f);
  }
  if (!sc) sc = load(scenario, overrides);
  sim::SimulationResult result;
  {
    py::gil_scoped_release release;
    result = sim::simulate(*sc);
    if (!out.empty()) sim::write_simulation_outputs(result, *sc, out);
  }
  raise_pending_signals();
  return simulation_dict(result, *sc);
}

py::dict trim(const py::object& aircraft, double veas_mps, double altitude_m, double gamma_deg,
              const py::object& overrides) {
  app::check_trim_request(veas_mps, altitude_m, gamma_deg);
  const std::string file = to_path(aircraft);
  const Overrides items = to_overrides(overrides);
  sim::TrimResult t;
  {
    py::gil_scoped_release release;
    const auto ac = models::load_aircraft(file, items);
    const sim::Dynamics dyn(ac);
    t = sim::trim(dyn, {veas_mps, altitude_m, gamma_deg * std::numbers::pi / 180.0});
  }
  return to_python(sim::trim_to_json(t));
}

py::dict modes(const py::object& aircraft, const py::object& overrides) {
  const std::string file = to_path(aircraft);
  const Overrides items = to_overrides(overrides);
  nlohmann::json record;
  {
    py::gil_scoped_release release;
    record = app::modes_json(*models::load_aircraft(file, items));
  }
  py::dict out = to_python(record);
  std::vector<double> f, z;
  std::vector<std::string> labels;
  for (const auto& mode : record["modes"]) {
    f.push_back(mode["frequency_hz"].get<double>());
    z.push_back(mode["damping_ratio"].get<double>());
    labels.push_back(mode["label"].get<std::string>());
  }
  out["frequency_hz"] = to_array(f);
  out["damping_ratio"] = to_array(z);
  out["labels"] = to_list(labels);
  return out;
}

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<sim::Scenario, std::shared_ptr<sim::Scenario>>(
      m, "Scenario", "A loaded scenario with its aircraft and laws (immutable).")
      .def_readonly("file", &sim::Scenario::file)
      .def_readonly("end_s", &sim::Scenario::end_s)
      .def_readonly("release_s", &sim::Scenario::release_s)
      .def_readonly("veas_mps", &sim::Scenario::veas_mps)
      .def_readonly("altitude_m", &sim::Scenario::altitude_m)
      .def_readonly("gamma_rad", &sim::Scenario::gamma_rad)
      .def_readonly("on_trailer", &sim::Scenario::on_trailer)
      .def_readonly("sensor_noise", &sim::Scenario::sensor_noise)
      .def_readonly("seed", &sim::Scenario::seed)
      .def_property_readonly("wind_enabled", [](const sim::Scenario& s) { return s.wind.enabled; })
      .def_property_readonly("aircraft", [](const sim::Scenario& s) { return s.aircraft->name; })
      .def_property_readonly("has_fcs", [](const sim::Scenario& s) { return s.laws != nullptr; })
      .def("__repr__", [](const sim::Scenario& s) {
        return "<hale.Scenario " + s.file + ": " + s.aircraft->name + ", " +
               std::to_string(s.end_s) + " s>";
      });

  m.def(
      "load_scenario",
      [](const py::object& path, const py::object& overrides) { return load(path, overrides); },
      py::arg("path"), py::arg("overrides") = py::none(),
      "Loads a scenario and the aircraft and laws it names; overrides: "
      "{'aircraft.uncertainty.cm_q_factor': 0.85, "
      "...} with the paths of --set (prefixes scenario., aircraft., fcs.).");
  m.def("simulate", &simulate, py::arg("scenario"), py::arg("overrides") = py::none(),
        py::arg("out") = py::none(),
        "Flies a scenario (a file or a Scenario) closed-loop as `hale sim`. Returns a dict: "
        "status, ok, reason, "
        "end_time_s, names, units, channels (name -> array), history (samples x channels), time_s, "
        "events, "
        "summary. With out, also writes out/timeseries.csv and out/summary.json.");
  m.def("trim", &trim, py::arg("aircraft"), py::arg("veas_mps"), py::arg("altitude_m") = 0.0,
        py::arg("gamma_deg") = 0.0, py::arg("overrides") = py::none(),
        "The equilibrium at an EAS [m/s], altitude [m] and flight-path angle [deg], as `hale trim "
        "--json`.");
  m.def("modes", &modes, py::arg("aircraft"), py::arg("overrides") = py::none(),
        "The flexible modes of an aircraft, as `hale modes --json`, plus arrays frequency_hz, "
        "damping_ratio, labels.");
}

}  // namespace hale::python
