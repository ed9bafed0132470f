#pragma once
// L-SHADE (Tanabe & Fukunaga 2014: success-history adaptive differential evolution with linear
// population size reduction) over a box, with per-parameter logarithmic or linear search
// coordinates (the Log-L-SHADE of Bierbaum et al. 2023 searches scale factors in log10).
//
// Deterministic for any thread count: all random numbers of a generation are drawn from one
// seeded engine before the trials are evaluated in parallel, each trial is evaluated
// independently, and selection, archive and memory updates run in index order afterwards.
//
// Lazy objective: a trial only needs to be compared with its parent, so the objective is asked
// whether it beats the parent's value and only then for its value. For a bisection-based
// objective a losing trial costs one feasibility test instead of a bisection. The parent's
// auxiliary number (for the IQC analysis: the slope of its margin model) travels with it.
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "iqc/multiplier.hpp"

namespace hale::iqc {

struct LshadeOptions {
  int np_init_per_dim = 18;  // NP_init = 18 D
  int np_min = 4;
  double p_best = 0.11;
  int memory_size = 5;
  double archive_rate = 1.4;
  int max_evaluations = 0;             // 0: 5 * NP_init
  double stop_relative_spread = 1e-3;  // stop when (worst - best) <= this * best (0: never)
  // Stop after this many consecutive generations in which the best value did not improve by more
  // than stop_relative_spread (relative); 0: never. The IQC analysis uses
  // seeded_stall_generations instead when its first member is a seed (a sweep's neighbouring
  // optimum, which the rest of the population rarely beats).
  int stall_generations = 0;
  int seeded_stall_generations = 3;
  std::uint64_t seed = 1;
  int threads = 0;  // 0: OpenMP default
  // Initial members after the first are evaluated in batches of this size against the best
  // value so far (a fixed size, so the result does not depend on the thread count).
  int init_batch = 8;
};

// Result of evaluating x against a parent: if `beats`, value is the objective value (below the
// parent's); otherwise the value is only known not to beat the parent. A parent with an infinite
// value asks for a full evaluation.
//
// A point without a finite value may report a constraint violation (>= 0, smaller is nearer the
// feasible set; for the IQC analysis: the share of the horizon on which the Riccati solution fails
// at the top of the search range). While no member has a value, L-SHADE ranks and selects members
// by it (Deb's feasibility rule, Deb 2000, Comput. Methods Appl. Mech. Engrg. 186): the search
// then moves towards the feasible set instead of drifting until a member happens to land in it.
struct LazyValue {
  double value = std::numeric_limits<double>::infinity();
  bool beats = false;
  double aux = std::numeric_limits<double>::quiet_NaN();
  double violation = std::numeric_limits<double>::infinity();
};

using LazyObjective =
    std::function<LazyValue(const std::vector<double>& x, const LazyValue& parent)>;

struct LshadeResult {
  std::vector<double> best_x;
  double best_value = std::numeric_limits<double>::infinity();
  double best_aux = std::numeric_limits<double>::quiet_NaN();
  int generations = 0;
  int evaluations = 0;
};

LshadeResult lshade_minimize(const LazyObjective& objective, const std::vector<ParameterSpec>& box,
                             const LshadeOptions& options,
                             const std::vector<std::vector<double>>& initial_guesses = {});

// Both searches stop early, with the best point found so far, once interrupt_requested()
// (common/interrupt.hpp): the caller decides what an interrupted search is worth.

// Local refinement after the global search: compass (coordinate pattern) search from the best
// point. The neighbours are y +- h scale_k e_k in one of the given coordinate systems y(theta)
// (default: the search coordinates, scale = box width), the systems taking turns by iteration,
// and, after a success, one Hooke-Jeeves pattern move, doubled each time it wins again; h starts
// at initial_step and is halved once every system in turn has found no neighbour that beats the
// current point, until it is below min_step. Taking turns halves an iteration's solves against
// probing all systems at once, for the same or a lower bound on the shipped takeoff (docs/iqc.md,
// Measurements). Each neighbour is tested once, in parallel, at the value the
// current point must be beaten by (best (1 - rel_tol)); of those that pass, only the `resolve`
// with the highest scores (for the IQC analysis: the margin of P(t0) at that level) get a value,
// and the best of them moves the point. Ties go to the lowest index, so the result does not
// depend on the thread count.
struct PolishOptions {
  double initial_step = 0.1;
  double min_step = 1e-3;
  double rel_tol = 1e-4;  // a neighbour must beat the current value by this (relative)
  int resolve = 2;
  // With resolve > 1: also test the point that takes every winning axis step of the iteration at
  // once, in place of the last of the `resolve` values.
  bool combine = true;
  int max_iterations = 60;
  int threads = 0;
};

struct PolishCoordinates {
  std::function<void(const std::vector<double>& theta, std::vector<double>& y,
                     std::vector<double>& scale)>
      to_linear;
  // false: y is outside the set of valid multipliers.
  std::function<bool(const std::vector<double>& y, std::vector<double>& theta)> to_theta;
};

struct PolishProbe {
  bool feasible = false;
  double score = 0.0;  // larger: more clearly below the level
  double margin = std::numeric_limits<double>::quiet_NaN();
};

struct PolishObjective {
  // Whether x beats `level`, with a score.
  std::function<PolishProbe(const std::vector<double>& x, double level)> probe;
  // The value of x, known to beat `level` (by `probe`).
  std::function<LazyValue(const std::vector<double>& x, double level, const PolishProbe& probe,
                          const LazyValue& parent)>
      resolve;
};

LshadeResult compass_polish(const PolishObjective& objective, const std::vector<ParameterSpec>& box,
                            const LshadeResult& start, const PolishOptions& options,
                            const std::vector<PolishCoordinates>& coordinates = {});

}  // namespace hale::iqc
