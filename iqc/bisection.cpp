#include "iqc/bisection.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hale::iqc {
namespace {

struct FeasiblePoint {
  double gamma;
  double margin;
};

// Root of the margin model through the feasible probes closest to gamma* (NaN if none): the pole
// model through three, the secant through two, or one point with the slope of a similar problem.
// phi is increasing and concave in gamma, so the secant lands below the root; the pole model is
// used when it lies between the secant and the lowest point.
double feasible_side_root(std::vector<FeasiblePoint> pts, double slope_hint) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (pts.empty()) return kNaN;
  std::sort(pts.begin(), pts.end(),
            [](const FeasiblePoint& a, const FeasiblePoint& b) { return a.gamma < b.gamma; });
  const auto& p1 = pts[0];
  if (pts.size() == 1) {
    if (!(slope_hint > 0.0) || !std::isfinite(slope_hint)) return kNaN;
    return p1.gamma - p1.margin / slope_hint;
  }
  const auto& p2 = pts[1];
  if (!(p2.margin > p1.margin) || !(p2.gamma > p1.gamma)) return kNaN;
  const double secant = p1.gamma - p1.margin * (p2.gamma - p1.gamma) / (p2.margin - p1.margin);
  if (!std::isfinite(secant) || !(secant < p1.gamma)) return kNaN;
  if (pts.size() >= 3) {
    // Pole model lambda = 1/phi = d + c / (gamma - r) through three points (closed form for r):
    // it also follows the saturation of phi away from gamma*.
    const auto& p3 = pts[2];
    const double l1 = 1.0 / p1.margin, l2 = 1.0 / p2.margin, l3 = 1.0 / p3.margin;
    const double a = (l1 - l2) * (p3.gamma - p1.gamma);
    const double b = (l1 - l3) * (p2.gamma - p1.gamma);
    const double pole = (b * p3.gamma - a * p2.gamma) / (b - a);
    if (std::isfinite(pole) && pole >= secant && pole < p1.gamma) return pole;
  }
  return secant;
}

// The same from below: an infeasible gamma escapes at t_e, and the distance |t_e - t0| of the
// escape from the initial time vanishes (nearly linearly) at gamma*. Secant through the two
// infeasible probes closest to gamma* (here `margin` holds |t_e - t0|).
double infeasible_side_root(std::vector<FeasiblePoint> pts) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (pts.size() < 2) return kNaN;
  std::sort(pts.begin(), pts.end(),
            [](const FeasiblePoint& a, const FeasiblePoint& b) { return a.gamma > b.gamma; });
  const auto& p2 = pts[0];  // closest to gamma*
  const auto& p1 = pts[1];
  if (!(p1.margin > p2.margin) || !(p2.gamma > p1.gamma)) return kNaN;
  const double r = p2.gamma + p2.margin * (p2.gamma - p1.gamma) / (p1.margin - p2.margin);
  return std::isfinite(r) && r > p2.gamma ? r : kNaN;
}

// The mean of the one-sided estimates inside (lo, hi) (either alone if the other is missing).
double model_root(const std::vector<FeasiblePoint>& above, const std::vector<FeasiblePoint>& below,
                  double slope_hint, double lo, double hi) {
  const double a = feasible_side_root(above, slope_hint);
  const double b = infeasible_side_root(below);
  const bool a_ok = std::isfinite(a) && a > lo && a < hi;
  const bool b_ok = std::isfinite(b) && b > lo && b < hi;
  if (a_ok && b_ok) return 0.5 * (a + b);
  if (a_ok) return a;
  if (b_ok) return b;
  return std::numeric_limits<double>::quiet_NaN();
}

double slope_of(std::vector<FeasiblePoint> pts) {
  if (pts.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  std::sort(pts.begin(), pts.end(),
            [](const FeasiblePoint& a, const FeasiblePoint& b) { return a.gamma < b.gamma; });
  const double s = (pts[1].margin - pts[0].margin) / (pts[1].gamma - pts[0].gamma);
  return s > 0.0 && std::isfinite(s) ? s : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void accumulate(MatrixOdeStats& total, const MatrixOdeStats& add) {
  total.steps += add.steps;
  total.rhs_evals += add.rhs_evals;
  total.lin_iters += add.lin_iters;
  total.prec_setups += add.prec_setups;
  total.prec_solves += add.prec_solves;
  total.jac_products += add.jac_products;
}

BisectionResult search_gamma(const FeasibilityTest& test, const SearchStart& start,
                             const BisectionOptions& options) {
  BisectionResult out;
  out.gamma_lower = std::max(start.lower, 0.0);
  std::vector<FeasiblePoint> pts, below;
  auto remember = [&](double g, double margin) {
    if (options.use_margin_model && std::isfinite(margin) && margin > 0.0)
      pts.push_back({g, margin});
  };
  const double t0 = start.t0_s;
  auto remember_below = [&](double g, const RdeResult& r) {
    if (options.use_margin_model && r.status == RdeStatus::kFiniteEscape && std::isfinite(t0) &&
        std::abs(r.time_s - t0) > 0.0)
      below.push_back({g, std::abs(r.time_s - t0)});
  };
  auto run = [&](double g) {
    RdeResult r = test(g);
    ++out.solves;
    accumulate(out.stats, r.stats);
    return r;
  };
  double hi = start.upper;
  double hi_margin = start.upper_margin;
  if (hi > 0.0) {
    remember(hi, hi_margin);
  } else {
    double g = std::max(start.guess, out.gamma_lower * (1.0 + options.rel_tol));
    const double g_max = options.max_gamma_ratio * std::max(start.guess, out.gamma_lower);
    // A small first step (a guess known to be close) doubles on every failure, up to a factor 4.
    double growth = start.growth > 1.0 ? std::min(start.growth, 4.0) : 4.0;
    while (true) {
      RdeResult r = run(g);
      if (r.feasible()) {
        hi = g;
        hi_margin = r.margin;
        remember(g, r.margin);
        break;
      }
      // A solve stopped by its step limit shows nothing about g, and the step count follows the
      // dynamics of the system, not gamma: a larger gamma would reach the limit as well, each
      // time at its full cost. The search ends there without a feasible gamma.
      if (r.status == RdeStatus::kStepLimit) {
        out.last_infeasible = std::move(r);
        return out;
      }
      out.gamma_lower = g;
      remember_below(g, r);
      out.last_infeasible = std::move(r);
      if (g >= g_max || out.solves >= options.max_solves) return out;
      g = std::min(growth * g, g_max);
      growth = std::min(4.0, 1.0 + 2.0 * (growth - 1.0));
    }
  }
  out.feasible = true;
  double lo = out.gamma_lower;
  // A member that beats its parent usually beats it by little: without a model, search downward
  // from the known feasible value with growing steps (1 %, 4 %, 16 %, ...).
  const bool downward = start.upper > 0.0;
  double step = 0.01;
  // Safeguard: every two model-placed probes must at least halve the bracket, else bisect once.
  int model_probes = 0;
  double width_ref = hi - lo;
  bool force_bisection = false;
  while (hi - lo > options.rel_tol * hi && out.solves < options.max_solves) {
    // Just inside the tolerance below hi (or above lo): one probe there closes the bracket if it
    // is infeasible (feasible).
    const double closing_hi = hi * (1.0 - 0.999 * options.rel_tol);
    const double closing_lo = lo / (1.0 - 0.999 * options.rel_tol);
    double g = std::numeric_limits<double>::quiet_NaN();
    bool from_model = false;
    if (!force_bisection) {
      const double est = model_root(pts, below, start.slope_hint, lo, hi);
      if (std::isfinite(est)) {
        // Aim a little above the estimate: a feasible probe near gamma* is the cheaper one (an
        // infeasible one integrates up to the escape level).
        g = est * (1.0 + 0.25 * options.rel_tol);
        if (g >= closing_hi) g = closing_hi;
        if (lo > 0.0 && g <= closing_lo) g = closing_lo;
        from_model = true;
      }
    }
    force_bisection = false;
    if (!from_model) {
      if (downward && pts.size() <= 1 && hi * (1.0 - step) > lo) {
        g = hi * (1.0 - step);
        step = std::min(4.0 * step, 0.5);
      } else {
        // Geometric midpoint once the bracket is positive: gains span decades.
        g = lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * hi;
      }
    }
    if (!(g > lo && g < hi)) g = lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * hi;
    RdeResult r = run(g);
    if (r.status == RdeStatus::kStepLimit) {
      // Undecided at g: hi stays the smallest gamma verified, the bracket as far as it got.
      out.last_infeasible = std::move(r);
      break;
    }
    if (r.feasible()) {
      hi = g;
      hi_margin = r.margin;
      remember(g, r.margin);
    } else {
      lo = g;
      remember_below(g, r);
      out.last_infeasible = std::move(r);
    }
    if (!from_model) {
      model_probes = 0;
      width_ref = hi - lo;
    } else if (++model_probes % 2 == 0) {
      force_bisection = hi - lo > 0.5 * width_ref;
      width_ref = hi - lo;
    }
  }
  out.gamma = hi;
  out.gamma_lower = lo;
  out.margin_at_gamma = hi_margin;
  out.margin_slope = slope_of(pts);
  return out;
}

BisectionResult bisect_gamma(const FeasibilityTest& test, double lower, double guess,
                             const BisectionOptions& options, double upper_known) {
  SearchStart start;
  start.lower = lower;
  start.guess = guess;
  start.upper = upper_known;
  return search_gamma(test, start, options);
}

}  // namespace hale::iqc
