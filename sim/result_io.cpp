#include "sim/result_io.hpp"

#include <filesystem>
#include <numbers>

#include "common/csv.hpp"
#include "common/error.hpp"

namespace hale::sim {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}

nlohmann::json trim_to_json(const TrimResult& t) {
  return {{"converged", t.converged},
          {"reason", t.reason},
          {"iterations", t.iterations},
          {"residual_norm", t.residual_norm},
          {"alpha_deg", t.alpha_rad * kRadToDeg},
          {"pitch_deg", t.pitch_rad * kRadToDeg},
          {"elevator_deg", t.elevator_rad * kRadToDeg},
          {"throttle", t.throttle},
          {"motor_speed_rps", t.motor_speed_rps},
          {"thrust_n", t.thrust_n},
          {"tas_mps", t.tas_mps},
          {"tip_deflection_m", t.tip_deflection_m},
          {"stall_alpha_deg", t.stall_alpha_rad * kRadToDeg},
          {"cm_alpha_per_rad", t.cm_alpha_per_rad},
          {"cm_q_per_rad", t.cm_q_per_rad},
          {"cl_alpha_per_rad", t.cl_alpha_per_rad}};
}

nlohmann::json summary_to_json(const SimulationResult& r, const Scenario& sc) {
  nlohmann::json j;
  j["scenario"] = sc.file;
  j["status"] = to_string(r.status);
  j["reason"] = r.reason;
  j["end_time_s"] = r.end_time_s;
  j["trim"] = trim_to_json(r.trim);
  j["events"] = nlohmann::json::array();
  for (const auto& e : r.events)
    j["events"].push_back({{"time_s", e.time_s}, {"name", e.name}, {"detail", e.detail}});
  if (r.history.rows() > 0) {
    nlohmann::json fin;
    for (std::size_t c = 0; c < r.channels.size(); ++c)
      fin[r.channels[c]] = r.history(r.history.rows() - 1, static_cast<Eigen::Index>(c));
    j["final"] = fin;
  }
  j["min_altitude_after_release_m"] = r.min_altitude_after_release_m;
  j["gust_amplitude_mps"] = r.gust_amplitude_mps;
  j["solver"] = {{"steps", r.solver.steps},
                 {"rhs_evaluations", r.solver.rhs_evaluations},
                 {"reinitialisations", r.solver.reinitialisations},
                 {"error_test_failures", r.solver.error_test_failures},
                 {"nonlinear_iterations", r.solver.nonlinear_iterations},
                 {"nonlinear_failures", r.solver.nonlinear_failures},
                 {"jacobian_evaluations", r.solver.jacobian_evaluations}};
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

void write_simulation_outputs(const SimulationResult& r, const Scenario& sc,
                              const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(folder + ": cannot create the output folder (" + ec.message() + ")");
  write_csv_file(folder + "/timeseries.csv", r.channels, r.history);
  write_text_file(folder + "/summary.json", summary_to_json(r, sc).dump(2) + "\n");
}

}  // namespace hale::sim
