#pragma once
// What a verb does besides parsing and printing, shared with the Python module (python/), so that
// neither writes it twice: the checks and settings of `hale linearize`, the JSON records of
// `hale margins` and `hale modes`, and the uncertainty bound and worst-case table of `hale iqc`.
// Checks throw hale::InputError with the verb's own messages (they name its options).
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "iqc/analysis.hpp"
#include "linearize/elevator_margins.hpp"
#include "linearize/takeoff_analysis.hpp"
#include "models/aircraft.hpp"
#include "sim/scenario.hpp"

namespace hale::app {

// hale linearize: the options beside --scenario, --out and --set.
struct LinearizeRequest {
  int order = 0;
  std::string reduction = "groups";  // linearize::reduction_method_name
  double grid_s = 0.05;
  double bound = 0.51;
  std::optional<std::string> campaign_file;  // default: linearize::campaign_for_scenario
  std::optional<double> gust_energy_m3ps2;
  std::optional<double> gust_airspeed_mps;
  double extra_delay_s = 0.0;
  bool parameter_channels = true;
  bool reference_trajectory = false;
};

// The range checks of the options, before anything is loaded.
void check_linearize_request(const LinearizeRequest& request);

// The analysis settings for `scenario` (loaded from `scenario_file`).
linearize::TakeoffAnalysisSettings takeoff_analysis_settings(const LinearizeRequest& request,
                                                             const std::string& scenario_file,
                                                             const sim::Scenario& scenario);

// hale trim: --veas, --altitude and --gamma-deg inside the envelope the trim covers.
void check_trim_request(double veas_mps, double altitude_m, double gamma_deg);

// hale modes --json: {"aircraft": name, "modes": [{mode, frequency_hz, damping_ratio, label}]}.
nlohmann::json modes_json(const models::Aircraft& aircraft);

// hale margins: --extra-delay-s in range (before the scenario is loaded), then --at inside the
// scenario's run, and the settings.
void check_margins_delay(double extra_delay_s);
linearize::ElevatorMarginSettings elevator_margin_settings(const sim::Scenario& scenario,
                                                           std::optional<double> at_s,
                                                           double extra_delay_s);

// hale margins --json.
nlohmann::json margins_json(const linearize::ElevatorMargins& result,
                            const std::string& scenario_file, bool with_modes);

// hale iqc --bound and --sweep-bound need a block whose bound is not fixed (InputError).
void require_settable_bound(const iqc::AnalysisProblem& problem, const std::string& problem_file);

// hale iqc --bound: b set on every block whose bound is not fixed (InputError if there is none,
// or b is out of range).
void set_uncertainty_bound(iqc::AnalysisProblem& problem, const std::string& problem_file,
                           double bound);

// hale iqc --worst-case-out: time_s and one column per disturbance channel (the plant's input
// names, or d1, d2, ...).
struct WorstCaseTable {
  std::vector<std::string> columns;
  Eigen::MatrixXd values;  // rows: samples
};
WorstCaseTable worst_case_table(const iqc::AnalysisProblem& problem,
                                const iqc::AnalysisResult& result);

}  // namespace hale::app
