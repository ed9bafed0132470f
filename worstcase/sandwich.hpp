#pragma once
// Both sides of the verdict at one disk bound b: the IQC upper bound of the analysis problem, the
// lower bound of the linear robust gain (linear_search.hpp) and the nonlinear lower bound (the
// search in the simulation, takeoff_search.hpp, warm-started from the IQC worst-case wind and
// the linear worst winds), so that lower (a real trajectory) <= true worst case <= upper.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "iqc/analysis.hpp"
#include "worstcase/linear_search.hpp"
#include "worstcase/takeoff_search.hpp"

namespace hale::worstcase {

struct Sandwich {
  double b = 0.0;
  double disturbance_norm = 0.0;
  bool iqc_feasible = false;
  double upper_m = 0.0;  // IQC bound on |e(T)| (gamma * disturbance norm)
  std::string iqc_reason;
  LinearLowerBound linear;  // linear.bound: the linear lower bound [m]
  std::optional<TakeoffSearchResult> nonlinear;
  double nonlinear_lower_m = 0.0;  // |dh(T)| of the best trajectory found
  double iqc_seconds = 0.0;
  double linear_seconds = 0.0;
  // (upper - lower) / upper with the larger of the two lower bounds (NaN without an upper bound).
  [[nodiscard]] double gap() const;
  [[nodiscard]] double lower_m() const;
};

// The wind direction of a problem's disturbance input (wind_north_mps, wind_east_mps,
// wind_down_mps); InputError for any other channel name.
Eigen::Vector3d wind_direction_of(const iqc::AnalysisProblem& problem);

// `search` carries the scenario, parameters and budget; b, the norm, the horizon, the wind
// direction and the warm starts (the IQC worst-case wind, the linear worst winds, any given in
// `search`) are set here from the problem. No nonlinear search when search.scenario_file is empty.
// With `known_upper` (a bound computed before, e.g. by a sweep) the IQC analysis is not repeated
// and its worst-case wind is not among the starts.
Sandwich sandwich_at(const iqc::AnalysisProblem& problem, double b, TakeoffSearchSettings search,
                     std::optional<double> known_upper = std::nullopt);

// The settings of a search as sandwich_at completes them (norm, horizon, direction, b).
void complete_search_settings(const iqc::AnalysisProblem& problem, double b,
                              TakeoffSearchSettings& search);

// A realisation's wind as a signal (its node values), to start another search from it.
iqc::Signal wind_signal(const Realisation& r);

nlohmann::json to_json(const Sandwich& s);

}  // namespace hale::worstcase
