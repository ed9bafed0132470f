// Binding of the campaign engine to the simulator (see takeoff_binding.hpp).
#include "cli/takeoff_binding.hpp"

#include <memory>
#include <numbers>

#include "common/error.hpp"
#include "common/yaml_access.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_cache.hpp"
#include "sim/simulation.hpp"

namespace {
namespace mc = hale::mc;

mc::RunStatus to_engine_status(hale::sim::RunStatus s) {
  switch (s) {
    case hale::sim::RunStatus::kOk:
      return mc::RunStatus::kOk;
    case hale::sim::RunStatus::kGroundContact:
      return mc::RunStatus::kGroundContact;
    case hale::sim::RunStatus::kDiverged:
      return mc::RunStatus::kDiverged;
    case hale::sim::RunStatus::kSolverError:
      return mc::RunStatus::kSolverError;
    case hale::sim::RunStatus::kTrimFailed:
      return mc::RunStatus::kTrimFailed;
  }
  return mc::RunStatus::kError;
}

// Nominal values of "scenario.", "aircraft." (and its referenced files) and "fcs." paths.
hale::NominalLookup nominal_lookup(const std::string& scenario_file) {
  const YAML::Node scenario = hale::load_yaml_file(scenario_file);
  const hale::YamlMap top(scenario, scenario_file);
  const std::string aircraft_file = top.file_path("aircraft");
  const std::string fcs_file = top.text("fcs") == "none" ? "" : top.file_path("fcs");
  return [scenario, scenario_file, aircraft_file, fcs_file](const std::string& path) {
    const auto dot = path.find('.');
    const std::string head = path.substr(0, dot);
    const std::string rest = dot == std::string::npos ? "" : path.substr(dot + 1);
    if (head == "scenario") return hale::number_at_path(scenario, rest, scenario_file);
    if (head == "fcs" && !fcs_file.empty())
      return hale::number_at_path(hale::load_yaml_file(fcs_file), rest, fcs_file);
    if (head == "aircraft") {
      const YAML::Node aircraft = hale::load_yaml_file(aircraft_file);
      const auto d2 = rest.find('.');
      const std::string file_key = rest.substr(0, d2);
      for (const char* k : {"structure", "propulsion", "actuators", "sensors"})
        if (file_key == k && d2 != std::string::npos) {
          const std::string file = hale::YamlMap(aircraft, aircraft_file).file_path(k);
          return hale::number_at_path(hale::load_yaml_file(file), rest.substr(d2 + 1), file);
        }
      return hale::number_at_path(aircraft, rest, aircraft_file);
    }
    throw hale::InputError("campaign", path, "",
                           "a path starting with scenario., aircraft. or fcs.");
  };
}

mc::RunResult run_one(hale::sim::ScenarioCache& scenarios, const mc::RunCase& c) {
  hale::sim::Scenario sc = scenarios.load(c.overrides);
  sc.seed = c.sensor_noise_seed;  // per-run streams derived by the engine from (master, index)
  sc.run_index = 0;
  const hale::sim::SimulationResult r = hale::sim::simulate(sc);
  mc::RunResult out;
  out.status = to_engine_status(r.status);
  out.reason = r.reason;
  out.metrics["gust_amplitude_mps"] = r.gust_amplitude_mps;
  out.metrics["min_altitude_after_release_m"] = r.min_altitude_after_release_m;
  if (r.history.rows() == 0) return out;
  const Eigen::VectorXd t = r.column("time_s");
  const Eigen::VectorXd h = r.column("altitude_m");
  const Eigen::VectorXd alpha = r.column("alpha_deg");
  const Eigen::VectorXd elevator = r.column("elevator_deg");
  const Eigen::VectorXd root = r.column("bending_moment_y0_nm");
  constexpr double kDeg = std::numbers::pi / 180.0;
  out.metrics["peak_alpha_rad"] = alpha.maxCoeff() * kDeg;
  if (root.size() > 0) out.metrics["peak_root_bending_moment_nm"] = root.cwiseAbs().maxCoeff();
  const auto& elev = sc.aircraft->actuators[0];
  const double dt = t.size() > 1 ? t(1) - t(0) : 0.0;
  double on_limit = 0.0;
  for (Eigen::Index i = 0; i < elevator.size(); ++i)
    if (elevator(i) * kDeg <= elev.min_rad + 1e-4 || elevator(i) * kDeg >= elev.max_rad - 1e-4)
      on_limit += dt;
  out.metrics["time_on_elevator_limits_s"] = on_limit;
  out.time_s.assign(t.data(), t.data() + t.size());
  out.channels["altitude_m"].assign(h.data(), h.data() + h.size());
  return out;
}

}  // namespace

namespace hale::cli {

hale::mc::CampaignBinding bind_takeoff(const std::string& scenario_file) {
  mc::CampaignBinding b;
  b.nominal = nominal_lookup(scenario_file);
  // One aircraft and one set of laws for every run that changes only scenario values and
  // uncertainty factors (the default campaign): the modes are computed once.
  auto scenarios = std::make_shared<hale::sim::ScenarioCache>(scenario_file);
  b.run = [scenarios](const mc::RunCase& c) { return run_one(*scenarios, c); };
  // Every file a run reads, read afresh (not through the cache, where a file loaded once is not
  // read again), for the campaign's fingerprint (mc::record_data_files).
  b.load_data = [scenario_file](const mc::RunCase& c) {
    (void)hale::sim::load_scenario(scenario_file, c.overrides);
  };
  b.channels = {"altitude_m"};  // what run_one records
  return b;
}

}  // namespace hale::cli
