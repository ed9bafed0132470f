#pragma once
// Search for the smallest feasible gamma of a fixed IQC matrix: Theorem 1's condition is monotone
// in gamma (a larger gamma lowers P(T) and the supply -gamma|d|^2, so a feasible gamma stays
// feasible), so the smallest feasible gamma is bracketed and the bracket shrunk. The returned
// gamma is always one whose RDE was solved to t0 (a guaranteed bound), never an interpolated
// value.
//
// The probes are placed with a model of the pole of P(t0): near the optimum gamma* one eigenvalue
// of P(t0) grows like c / (gamma - gamma*), so the margin phi = 1 / lambda_max(P(t0)) of every
// feasible solve is a smooth, nearly linear function of gamma that vanishes at gamma*. Its root,
// by secant or inverse quadratic interpolation through the feasible probes, is the next probe
// (a little above it, where the model usually errs), and once the model points within the
// tolerance below the feasible end a single probe there closes the bracket. Safeguards fall back
// to geometric bisection whenever the model is unavailable or the bracket does not halve, so the
// search is never much slower than plain bisection and usually needs 3-5 solves.
#include <functional>
#include <limits>

#include "iqc/riccati.hpp"

namespace hale::iqc {

struct BisectionOptions {
  double rel_tol = 1e-4;         // stop when (hi - lo) <= rel_tol * hi
  double max_gamma_ratio = 1e6;  // give up above this multiple of the starting guess
  int max_solves = 200;
  bool use_margin_model = true;  // place probes with the pole model (false: plain bisection)
};

struct BisectionResult {
  bool feasible = false;
  double gamma = 0.0;        // smallest gamma verified feasible (if feasible)
  double gamma_lower = 0.0;  // largest gamma known infeasible, or the given lower bound
  int solves = 0;
  RdeResult last_infeasible;  // why the lower end fails (for reports)
  MatrixOdeStats stats;       // summed over solves
  // Slope d(phi)/d(gamma) of the margin near gamma* from the two lowest feasible probes (NaN if
  // fewer than two): a starting model for a neighbouring multiplier.
  double margin_slope = std::numeric_limits<double>::quiet_NaN();
  double margin_at_gamma = std::numeric_limits<double>::quiet_NaN();  // phi at `gamma`
};

using FeasibilityTest = std::function<RdeResult(double gamma)>;

// Where a search starts. lower: a value known not to exceed the optimum (0 if unknown).
// guess: first value to try; if it is infeasible the bracket grows by the factor `growth`, whose
// excess over 1 doubles at every further failure (at most 4), up to max_gamma_ratio * guess. upper
// > 0: a gamma already verified feasible (the search stays below it), with its margin if known.
// slope_hint: d(phi)/d(gamma) of a similar problem (NaN if none), used only to place the first
// probe below a single feasible point.
struct SearchStart {
  double lower = 0.0;
  double guess = 1.0;
  double upper = 0.0;
  double upper_margin = std::numeric_limits<double>::quiet_NaN();
  double slope_hint = std::numeric_limits<double>::quiet_NaN();
  double growth = 4.0;
  // Initial time of the horizon (where an infeasible RDE escapes last); NaN: escape times unused.
  double t0_s = std::numeric_limits<double>::quiet_NaN();
};

BisectionResult search_gamma(const FeasibilityTest& test, const SearchStart& start,
                             const BisectionOptions& options);

// The classic interface: search_gamma from {lower, guess, upper_known}.
BisectionResult bisect_gamma(const FeasibilityTest& test, double lower, double guess,
                             const BisectionOptions& options, double upper_known = 0.0);

void accumulate(MatrixOdeStats& total, const MatrixOdeStats& add);

}  // namespace hale::iqc
