#pragma once
// The whole linear analysis of a takeoff scenario, as `hale linearize` runs it:
//   1. the nominal takeoff (no wind, no noise) with every state recorded;
//   2. plant Jacobians on the grid from release to the end (all states, round-off removed);
//   3. the Fig. 6 interconnection at every grid time with the continuous law of the scenario's
//      mode, the Pade sensor delays, the disk LFT at the elevator, a channel for every covered
//      derivative factor, and the wind input (its norm bound, the campaign's largest gust, is
//      the problem's disturbance_norm);
//   4. exact removal of the states the analysis channels cannot see (the lateral ones in
//      symmetric flight), then optional residualisation to the requested order with its error;
//   5. the nominal final-time gain d -> e(T) from the Gramian (adjoint), for the IQC check.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "fcs/continuous_law.hpp"
#include "linearize/analysis_loop.hpp"
#include "linearize/campaign_ranges.hpp"
#include "linearize/model_reduction.hpp"
#include "linearize/structural_pruning.hpp"
#include "linearize/trajectory.hpp"
#include "linearize/wind_scaling.hpp"

namespace hale::linearize {

enum class ReductionMethod {
  kPhysicalGroups,
  kBalancedResidualised,
  kBalancedTruncated,
};

// "groups", "balanced", "balanced-truncated" (the names of `hale linearize --reduction`).
std::string reduction_method_name(ReductionMethod method);
// The method of a name above; an InputError naming `key` otherwise.
ReductionMethod reduction_method(const std::string& name, const std::string& key);

struct TakeoffAnalysisSettings {
  double grid_s = 0.05;
  int order = 0;        // 0: keep every state the channels need
  double bound = 0.51;  // disk bound b written into the problem file (paper: design margins)
  WindScalingSettings wind;
  double extra_sensor_delay_s = 0.0;
  JacobianOptions jacobian;
  double round_off_ratio = kRoundOffRatio;
  // LFT channels after the disk's, one static real parameter each (analysis_loop.hpp).
  std::vector<ParameterRange> parameters;
  // nu of their static_real blocks in the problem file: 1, since constant D scalings (nu = 0,
  // where the skew G of a scalar vanishes) do not prove the shipped takeoff's design b with the
  // disk (infeasible at b = 0.51, feasible up to b = 0.3).
  int parameter_basis_order = 1;
  // Fly the trajectory with the derivative factors at 1 and linearise the aircraft with its own
  // factors along it: the model the parameter channels give when closed (the takeoff flown at
  // the factors themselves lies a little apart, docs/linearize.md).
  bool reference_trajectory = false;
  // Spanwise shapes of the unsteady lag groups (model_reduction.hpp, lag_shapes) kept when the
  // model is reduced: those with at least this fraction of their group's largest energy.
  double lag_shape_energy = 1e-3;
  // How the model (with its lag shapes) is brought to `order`: residualising physical state
  // groups fastest first (plan_reduction), or one constant balanced projection over the horizon
  // from the Gramians of every input and of e(T) and the v outputs (balanced_reduction).
  ReductionMethod reduction = ReductionMethod::kPhysicalGroups;
  // The balanced methods' weight of the v outputs against e(T) (BalancedReductionRequest).
  double balanced_v_weight = 1.0;
};

struct TakeoffAnalysis {
  bool ok = false;
  std::string reason;
  NominalRun nominal;
  double t0_s = 0.0;  // release
  double tf_s = 0.0;  // end of the scenario
  std::vector<double> grid;
  LtvPlant plant;
  RoundOffReport round_off;  // summed count, largest over the grid
  fcs::ContinuousLaw law;
  WindScaling wind;
  LtvModel loop_full;  // every state of plant, delays and law
  LtvModel loop;       // the states the channels need
  std::vector<std::string> removed_states;
  std::vector<ParameterChannel> parameters;  // as in the loop, in the order of the settings
  std::vector<LagShapes> lag_shapes;         // of the unsteady model, when reduced
  ReductionPlan plan;                        // on the model with the lag shapes (groups)
  BalancedReduction balanced;                // of the model with the lag shapes (balanced)
  LtvModel reduced;                          // the analysis model written for the IQC engine
  ReductionError reduction;                  // [w; d] -> e
  ReductionError reduction_d;                // d -> e, the nominal channel
  ReductionError reduction_w;                // w -> e
  double v_error_frozen = 0.0;               // w -> v, frozen at t0, mid-horizon and T (largest)
  GainResult nominal_gain;                   // d -> e(T) of the analysis model, Gramian value
  GainResult nominal_gain_full;              // of the unreduced model
  double linearisation_s = 0.0;              // wall time of step 2
  double total_s = 0.0;
};

TakeoffAnalysis analyse_takeoff(const sim::Scenario& scenario,
                                const TakeoffAnalysisSettings& settings);

// Writes plant.mat, analysis.mat, problem.yaml and summary.json into `dir` (created).
void write_takeoff_analysis(const TakeoffAnalysis& analysis,
                            const TakeoffAnalysisSettings& settings, const std::string& dir);

nlohmann::json summary_json(const TakeoffAnalysis& analysis,
                            const TakeoffAnalysisSettings& settings);

}  // namespace hale::linearize
