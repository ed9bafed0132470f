#pragma once
// The seven steps of the study (study.hpp). Each writes its files into `dir` and returns its
// results (study_results.hpp, kept as JSON in dir/step.json for --resume); earlier steps' results
// come in `done`.
#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

#include "cli/study/study_config.hpp"
#include "cli/study/study_results.hpp"
#include "iqc/analysis.hpp"

namespace hale::study {

struct StepContext {
  std::string dir;        // this step's folder
  std::string study_dir;  // the study's folder
  int threads = 0;        // IQC population and Monte-Carlo threads (0: all cores)
  bool resume = false;    // continue an interrupted Monte-Carlo campaign
  bool quiet = false;
  const StudyResults* done = nullptr;  // results of the finished steps
  std::ostream* log = nullptr;
};

// Input that only the steps would read: the campaign file and the dispersion the envelope
// covers (a key drawn from an unbounded distribution is an InputError).
void check_study_inputs(const StudyConfig& c);

NominalResult step_nominal(const StudyConfig& c, const StepContext& x);
LinearizeResult step_linearize(const StudyConfig& c, const StepContext& x);
BoundsResult step_bounds(const StudyConfig& c, const StepContext& x);
HorizonsResult step_horizons(const StudyConfig& c, const StepContext& x);
WorstCaseResult step_worst_case(const StudyConfig& c, const StepContext& x);
MonteCarloResult step_montecarlo(const StudyConfig& c, const StepContext& x);
LowerBoundsResult step_lower_bounds(const StudyConfig& c, const StepContext& x);

// A multiplier feasible at b covers every smaller b (the uncertainty sets are nested), so the
// bound at b is at most the bound at any larger b: where the optimiser missed that (near the edge
// of feasibility its optima are the least reliable), the next larger b's multiplier is verified
// at the smaller b (`p` at that b) and kept if its bound is lower, from the top down (as
// iqc::sweep_bound). `sweep` is sorted by b; a replaced record is marked not optimised.
void nest_bounds(const iqc::AnalysisProblem& p, std::vector<BoundRecord>& sweep, std::ostream& log);

// Gain and phase margin equivalents of the disk bound b: +-20 log10((1 + b) / (1 - b)) dB and
// +-2 atan(b) (docs/linearize.md, Loop margins).
double disk_gain_margin_db(double b);
double disk_phase_margin_deg(double b);

// The claims of the study (docs/study.md) from the steps' results, and the report.
nlohmann::json check_claims(const StudyConfig& c, const StudyResults& done,
                            const std::string& study_dir);
void write_report(const StudyConfig& c, const StudyResults& done, const nlohmann::json& claims,
                  const std::string& study_dir);

}  // namespace hale::study
