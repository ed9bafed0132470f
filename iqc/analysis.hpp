#pragma once
// The robust finite-horizon analysis (Eq. 12): minimise gamma over the multiplier variables with
// L-SHADE around a bisection on gamma for each fixed M; the nominal gain when there is no
// uncertainty; worst-case disturbances; sweeps over the bound b and the horizon T.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "iqc/bisection.hpp"
#include "iqc/gramian.hpp"
#include "iqc/lshade.hpp"
#include "iqc/multiplier.hpp"
#include "iqc/riccati.hpp"

namespace hale::iqc {

struct AnalysisSettings {
  RdeOptions rde;                // final bisection and nominal analyses
  double member_rel_tol = 1e-5;  // Riccati tolerance of the polish (search resolution 1e-4)
  double lshade_rel_tol = 1e-4;  // Riccati tolerance of L-SHADE's members (resolution 1e-3)
  // Escape level while the optimiser explores (relative, as RdeOptions::escape_ratio): declaring
  // escape there over-estimates a member's gamma* by about 1e-6 relative, far below the member
  // resolution, and saves a fifth of the steps of an infeasible solve (docs/iqc.md).
  double member_escape_ratio = 1e6;
  BisectionOptions bisection;   // for optimiser members (coarse)
  double final_rel_tol = 1e-5;  // refinement of the best multiplier
  LshadeOptions optimizer;
  // Initial members of the population (search coordinates), e.g. the optimum of a neighbouring
  // analysis in a sweep; the first is evaluated fully, the centre of the box follows them.
  std::vector<std::vector<double>> seeds;
  bool polish = true;  // compass search from the optimiser's best point
  // With seeds: no population, the polish starts at the first seed (L-SHADE runs only if that
  // seed is infeasible). For a family of neighbouring problems (the study's envelope over
  // horizons and trajectories), where a neighbour's optimum lies close to this one's.
  bool seeded_polish_only = false;
  double polish_rel_tol = 1e-4;  // search resolution of the polish
  MatrixOdeOptions gramian;
  int worst_case_samples = 1001;
  // Check against a cheap lower bound (L2-to-Euclidean metric): the best exact gain of the plant
  // closed with `lower_bound_samples` static members of the set (sampled_lower_bound). A bound
  // more than restart_gap (relative) above it starts the optimiser again, up to `restarts`
  // times, from another random population without seeds; the better result is kept and one still
  // above it carries a warning. The gap is not an error in itself: the IQC relaxation and dynamic
  // members can lie well above the static ones near the edge of feasibility.
  int lower_bound_samples = 9;
  double restart_gap = 0.25;
  int restarts = 1;
};

struct AnalysisProblem {
  LtvSystem plant;  // inputs [w; d], outputs [v; e]
  int nw = 0;
  int nv = 0;
  Horizon horizon;
  Metric metric = Metric::kL2ToEuclidean;
  IqcMultiplier uncertainty;  // empty: nominal analysis
  double disturbance_norm = 1.0;
  AnalysisSettings settings;
  [[nodiscard]] int nd() const { return plant.nu() - nw; }
  [[nodiscard]] int ne() const { return plant.ny() - nv; }
};

struct AnalysisResult {
  bool feasible = false;
  double gamma = 0.0;        // guaranteed gain (|e(T)| <= gamma ||d||, or ||e|| <= gamma ||d||)
  double gamma_lower = 0.0;  // largest gamma found infeasible for the final multiplier
  double bound = 0.0;        // gamma * disturbance_norm
  std::string reason;        // why infeasible (R, finite escape at t, ..., "interrupted": Ctrl-C)
  double nominal_gamma = 0.0;
  std::vector<double> theta;
  nlohmann::json multiplier;
  int bisection_iterations = 0;  // solves of the final refinement
  int optimizer_generations = 0;
  int optimizer_evaluations = 0;
  int polish_iterations = 0;
  long optimizer_solves = 0;  // Riccati solves of L-SHADE (members)
  long polish_solves = 0;     // Riccati solves of the polish
  long riccati_solves = 0;
  MatrixOdeStats stats;
  double seconds = 0.0;
  double sampled_lower = 0.0;  // best sampled static member (0: not computed)
  int restarts = 0;            // optimiser restarts after a large gap to sampled_lower
  std::string warning;         // a bound still far above sampled_lower after the restarts
};

// The analysis of a problem. A set that is {Delta = 0} (every block bounded by 0) is analysed as
// the nominal problem d -> e.
AnalysisResult analyse(const AnalysisProblem& problem);

// A lower bound of the robust gain (L2-to-Euclidean metric): the largest exact (Gramian) gain of
// the plant closed with w_k = delta_k E v_k, delta_k = lo_k + f (hi_k - lo_k) of each block's
// static gains (IqcBlock::static_gains) for `samples` fractions f in [0, 1], and with every block
// at either end of its range when there are 2 to 4 blocks. Loops that are not well posed
// (I - Delta D_vw singular) are skipped.
struct SampledLowerBound {
  double gamma = 0.0;
  std::vector<double> deltas;  // one per block, of the best sample
  int samples = 0;             // closed loops evaluated
};
SampledLowerBound sampled_lower_bound(const AnalysisProblem& problem, int samples);

// The nominal part of a problem: the plant from d to e, no uncertainty.
AnalysisProblem nominal_part(const AnalysisProblem& problem);

// The problem with the blocks at `blocks` (indices into problem.uncertainty.blocks()) taken out,
// their Delta = 0: the w inputs and v outputs they act on are dropped from the plant, the other
// blocks, channels and names stay (the nominal gain d -> e is the same).
AnalysisProblem without_blocks(const AnalysisProblem& problem,
                               const std::vector<std::size_t>& blocks);

// The indices of the blocks whose bound is fixed (IqcBlock::bound_is_fixed), e.g. the parameter
// channels `hale linearize` writes beside the disk.
std::vector<std::size_t> fixed_bound_blocks(const AnalysisProblem& problem);

// Gain for one fixed multiplier (theta in search coordinates), by bisection.
BisectionResult gain_for_multiplier(const AnalysisProblem& problem, const LtvSystem& H,
                                    const std::vector<double>& theta, double lower, double guess,
                                    const BisectionOptions& options, double upper_known = 0.0);

BisectionResult gain_for_multiplier(const AnalysisProblem& problem, const LtvSystem& H,
                                    const std::vector<double>& theta, double lower, double guess,
                                    const BisectionOptions& options, const RdeOptions& rde,
                                    double upper_known = 0.0);

// The analysis of one fixed multiplier (theta in search coordinates), without a search over
// multipliers: the smallest gamma verified at the final tolerance, searched from `guess` (upward
// in steps of 1 % if it is infeasible), with the nominal gain. Any feasible multiplier gives a
// guaranteed bound; e.g. a neighbouring problem's optimum, whose bound here is close to optimal.
AnalysisResult analyse_multiplier(const AnalysisProblem& problem, const std::vector<double>& theta,
                                  double guess);
// The smallest gamma verified at the final tolerance for one multiplier, searched from `guess`
// (upward in steps of 1 % if it is infeasible).
BisectionResult verify_multiplier(const AnalysisProblem& problem, const std::vector<double>& theta,
                                  double guess);

// Sweeps (docs/iqc.md, Sweeps): one analysis per value, in increasing order, each seeded with
// the optimum of the last feasible value before it (the first member of its population). For the
// bound, a multiplier of b also covers every smaller b, so the results are made non-decreasing
// in b: where the bound of b_k exceeds that of the next larger b, that multiplier is verified at
// b_k. Results are returned in the order of the values given.
std::vector<AnalysisResult> sweep_bound(const AnalysisProblem& base,
                                        const std::vector<double>& bounds);
std::vector<AnalysisResult> sweep_final_time(const AnalysisProblem& base,
                                             const std::vector<double>& final_times_s);

// The extended system of a problem (plant plus the uncertainty's filter).
LtvSystem extended_system(const AnalysisProblem& problem);

// Worst-case disturbance scaled to the disturbance norm, on equally spaced samples of the
// horizon: exactly from the Gramian and adjoint for the nominal case, from the Riccati solution
// just below the optimal gamma for the uncertain case (Iannelli, Seiler, Marcos 2019).
Signal worst_case_disturbance(const AnalysisProblem& problem, const AnalysisResult& result);

nlohmann::json to_json(const AnalysisResult& result, const AnalysisProblem& problem);

// A sweep has at most this many points (each one is a full analysis).
inline constexpr int kMaxSweepPoints = 1000;

// "START:STEP:STOP" with finite numbers, STEP > 0, STOP >= START and at most kMaxSweepPoints
// points; anything else is an InputError naming `what`.
std::vector<double> parse_range(const std::string& text, const std::string& what);

}  // namespace hale::iqc
