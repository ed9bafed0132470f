// L-SHADE (iqc/lshade.hpp, lshade_minimize) and the compass polish (compass_polish) on test
// functions with known optima:
// - a sphere with its optimum 0 at a shifted point, Rosenbrock's valley (optimum 0 at (1, ..., 1))
//   and a shifted Rastrigin function (global optimum 0 at the shift, local minima near every
//   integer offset from it, values about the squared offset): the point found against the known
//   optimum; for Rastrigin and Rosenbrock that the global basin was found on every seed tried;
// - found while writing these, kept as DISABLED_ tests with their cause: on non-separable
//   functions (Rosenbrock, a rotated ellipsoid) the lazy start leaves the crossover memory
//   terminal (CR = 0) and the search stalls short of the optimum; the stall rule counts every
//   generation as an improvement when the best value is negative;
// - reproducibility: bit-identical results for a seed, other results for another seed, the same
//   result for 1, 2 and 3 threads; the evaluation count against the objective's own count; the
//   lazy contract (a value reported with beats = false is never used);
// - the polish: from a start point it reaches the optimum of a separable quadratic to half its
//   final step, the projection of an optimum outside the box onto the box exactly, the optimum of
//   a rotated ill-conditioned quadratic when given the rotated coordinates, never more than
//   `resolve` value requests per iteration, and the same result for any thread count;
// - Deb's feasibility rule leading L-SHADE into a feasible set too small to be sampled, and the
//   polish's combined step moving every winning axis at once (analytic iteration counts).
#include "iqc/lshade.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "common/interrupt.hpp"

namespace hale::iqc {
namespace {

using Point = std::vector<double>;
using Function = std::function<double(const Point&)>;

std::vector<ParameterSpec> box(std::size_t d, double lower, double upper) {
  std::vector<ParameterSpec> b(d);
  for (std::size_t j = 0; j < d; ++j)
    b[j] = {"x" + std::to_string(j), ParameterScale::kLinear, lower, upper};
  return b;
}

// A lazy objective from a plain function: beats when strictly below the parent (any value beats
// an infinite parent). `junk_when_losing`: the value reported for a losing trial is NaN, which
// the optimiser must never use.
LazyObjective lazy(Function f, std::atomic<long>* calls = nullptr, bool junk_when_losing = false) {
  return [f = std::move(f), calls, junk_when_losing](const Point& x, const LazyValue& parent) {
    if (calls != nullptr) calls->fetch_add(1, std::memory_order_relaxed);
    const double v = f(x);
    LazyValue r;
    r.beats = !std::isfinite(parent.value) || v < parent.value;
    r.value = r.beats || !junk_when_losing ? v : std::numeric_limits<double>::quiet_NaN();
    r.aux = v;
    return r;
  };
}

Function shifted_sphere(Point c) {
  return [c = std::move(c)](const Point& x) {
    double s = 0.0;
    for (std::size_t j = 0; j < x.size(); ++j) s += (x[j] - c[j]) * (x[j] - c[j]);
    return s;
  };
}

double rosenbrock(const Point& x) {
  double s = 0.0;
  for (std::size_t j = 0; j + 1 < x.size(); ++j)
    s += 100.0 * std::pow(x[j + 1] - x[j] * x[j], 2) + std::pow(1.0 - x[j], 2);
  return s;
}

Function shifted_rastrigin(Point c) {
  return [c = std::move(c)](const Point& x) {
    double s = 10.0 * static_cast<double>(x.size());
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double z = x[j] - c[j];
      s += z * z - 10.0 * std::cos(2.0 * std::numbers::pi * z);
    }
    return s;
  };
}

double max_abs_difference(const Point& a, const Point& b) {
  double m = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) m = std::max(m, std::abs(a[j] - b[j]));
  return m;
}

LshadeOptions full_budget(int evaluations, std::uint64_t seed, int threads = 1) {
  LshadeOptions o;
  o.max_evaluations = evaluations;
  o.stop_relative_spread = 0.0;  // run the whole budget: the optima are 0, a relative stop is moot
  o.seed = seed;
  o.threads = threads;
  return o;
}

TEST(Lshade, ShiftedSphereReachesItsOptimum) {
  const Point c = {1.2, -0.7, 2.5, -3.1, 0.4};
  std::atomic<long> calls{0};
  const auto f = shifted_sphere(c);
  const LshadeResult r = lshade_minimize(lazy(f, &calls), box(5, -5.0, 5.0), full_budget(15000, 1));
  std::printf("[ measured ] sphere 5-D: f = %.3e, |x - c|_inf = %.3e, %d evaluations\n",
              r.best_value, max_abs_difference(r.best_x, c), r.evaluations);
  EXPECT_LT(r.best_value, 1e-12);
  EXPECT_LT(max_abs_difference(r.best_x, c), 1e-6);
  EXPECT_EQ(r.best_value, f(r.best_x)) << "the value belongs to the point returned";
  // Each initial member and each trial is one objective call.
  EXPECT_EQ(calls.load(), r.evaluations);
  const int np_init = 18 * 5;
  EXPECT_GE(r.evaluations, 15000);
  EXPECT_LT(r.evaluations, 15000 + np_init) << "stops within one generation of the budget";
}

// Rosenbrock in 4-D has, besides its global minimum 0 at (1, 1, 1, 1), a local one of about 3.70
// near (-0.78, 0.61, 0.38, 0.15): a best value below 1 is in the global valley.
TEST(Lshade, RosenbrockEndsInTheGlobalValley) {
  const Point ones(4, 1.0);
  double worst = 0.0, worst_distance = 0.0;
  for (int seed = 1; seed <= 4; ++seed) {
    const LshadeResult r =
        lshade_minimize(lazy(rosenbrock), box(4, -3.0, 3.0), full_budget(40000, seed));
    EXPECT_LT(r.best_value, 1.0) << "seed " << seed;
    worst = std::max(worst, r.best_value);
    worst_distance = std::max(worst_distance, max_abs_difference(r.best_x, ones));
  }
  std::printf(
      "[ measured ] Rosenbrock 4-D, 40000 evaluations, 4 seeds: worst f = %.3e, worst |x - 1|_inf "
      "= %.3e\n",
      worst, worst_distance);
}

// What L-SHADE should reach on Rosenbrock 4-D with 40000 evaluations, and does not: f = 4e-4 to
// 0.38 on all eight seeds (measured; 100000 or 200000 evaluations do not help). The cause is the
// lazy start: an initial member is only given a value if it beats the best member so far, so 59
// to 69 of the 72 initial members stay unresolved, rank last and can only be replaced by a trial
// that beats the best member. With so few successful trials per generation the memory of crossover
// rates drifts low and every slot becomes terminal (CR = 0 for good, L-SHADE's rule when a
// generation's successes all had CR = 0): each trial then changes one coordinate only, which
// cannot follow a curved valley. Evaluating every initial member fully (the parent of the initial
// batches an empty LazyValue instead of the best so far; a one-line experiment) reaches f = 0 on
// all eight seeds with no terminal slot (M_CR about 0.95). Enable when the start is changed.
TEST(Lshade, DISABLED_RosenbrockReachesTheValleyMinimum) {
  const Point ones(4, 1.0);
  for (int seed = 1; seed <= 8; ++seed) {
    const LshadeResult r =
        lshade_minimize(lazy(rosenbrock), box(4, -3.0, 3.0), full_budget(40000, seed));
    EXPECT_LT(r.best_value, 1e-10) << "seed " << seed;
    EXPECT_LT(max_abs_difference(r.best_x, ones), 1e-4) << "seed " << seed;
  }
}

// The same cause on a rotated ellipsoid (condition 1e6, not separable): three of eight seeds end
// at f = 2.6 to 48 after 20000 evaluations (all eight reach 1e-24 or less with a full start).
TEST(Lshade, DISABLED_RotatedEllipsoidReachesItsOptimum) {
  const Point c = {0.3, 0.3, 0.3, 0.3};
  // Rotation: Givens rotations in the planes (0,1), (1,2), (2,3), (0,3).
  double Q[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  auto givens = [&](int a, int b, double t) {
    for (int k = 0; k < 4; ++k) {
      const double qa = Q[a][k], qb = Q[b][k];
      Q[a][k] = std::cos(t) * qa - std::sin(t) * qb;
      Q[b][k] = std::sin(t) * qa + std::cos(t) * qb;
    }
  };
  givens(0, 1, 0.5);
  givens(1, 2, 0.7);
  givens(2, 3, 0.9);
  givens(0, 3, 0.3);
  const Function f = [&](const Point& x) {
    double s = 0.0;
    for (int i = 0; i < 4; ++i) {
      double y = 0.0;
      for (int k = 0; k < 4; ++k)
        y += Q[i][k] * (x[static_cast<std::size_t>(k)] - c[static_cast<std::size_t>(k)]);
      s += std::pow(10.0, 2.0 * i) * y * y;
    }
    return s;
  };
  for (int seed = 1; seed <= 8; ++seed) {
    const LshadeResult r = lshade_minimize(lazy(f), box(4, -3.0, 3.0), full_budget(20000, seed));
    EXPECT_LT(r.best_value, 1e-12) << "seed " << seed;
  }
}

// Rastrigin: the nearest local minimum to the global one has a value of about 1 (an offset of
// about 1 in one coordinate), so f < 0.5 and |x - c|_inf < 0.5 mean the global basin was found.
TEST(Lshade, ShiftedRastriginFindsTheGlobalBasin) {
  for (std::size_t d : {2u, 3u}) {
    const Point c = d == 2 ? Point{1.3, -2.1} : Point{1.3, -2.1, 0.65};
    const auto f = shifted_rastrigin(c);
    int found = 0;
    double worst_distance = 0.0;
    const int seeds = 5;
    for (int seed = 1; seed <= seeds; ++seed) {
      const LshadeResult r =
          lshade_minimize(lazy(f), box(d, -5.12, 5.12), full_budget(d == 2 ? 8000 : 20000, seed));
      const double distance = max_abs_difference(r.best_x, c);
      if (r.best_value < 0.5 && distance < 0.5) ++found;
      worst_distance = std::max(worst_distance, distance);
      // In the global basin the optimiser converges onto the optimum itself.
      EXPECT_LT(r.best_value, 1e-9) << d << "-D, seed " << seed;
    }
    std::printf(
        "[ measured ] Rastrigin %zu-D: global basin on %d of %d seeds, worst |x - c|_inf %.2e\n", d,
        found, seeds, worst_distance);
    EXPECT_EQ(found, seeds);
  }
}

TEST(Lshade, ReproducibleForASeedAndForAnyThreadCount) {
  const auto run = [](std::uint64_t seed, int threads) {
    return lshade_minimize(lazy(rosenbrock), box(3, -3.0, 3.0), full_budget(2000, seed, threads));
  };
  const LshadeResult a = run(5, 1);
  const LshadeResult b = run(5, 1);
  EXPECT_EQ(a.best_x, b.best_x);  // bit-identical: std::vector<double> ==
  EXPECT_EQ(a.best_value, b.best_value);
  EXPECT_EQ(a.generations, b.generations);
  EXPECT_EQ(a.evaluations, b.evaluations);
  for (int threads : {2, 3}) {  // 3: an uneven split of the members
    const LshadeResult t = run(5, threads);
    EXPECT_EQ(a.best_x, t.best_x) << threads << " threads";
    EXPECT_EQ(a.best_value, t.best_value) << threads << " threads";
    EXPECT_EQ(a.generations, t.generations) << threads << " threads";
  }
  const LshadeResult other = run(6, 1);
  EXPECT_NE(a.best_x, other.best_x) << "another seed, another search";
}

// A value reported with beats = false is only known not to beat the parent: replacing it by NaN
// must change nothing.
TEST(Lshade, ValuesOfLosingTrialsAreNeverUsed) {
  const auto f = shifted_sphere({0.5, -1.5, 2.0});
  const LshadeResult eager = lshade_minimize(lazy(f), box(3, -4.0, 4.0), full_budget(4000, 9));
  const LshadeResult junk =
      lshade_minimize(lazy(f, nullptr, true), box(3, -4.0, 4.0), full_budget(4000, 9));
  EXPECT_EQ(eager.best_x, junk.best_x);
  EXPECT_EQ(eager.best_value, junk.best_value);
  EXPECT_EQ(eager.generations, junk.generations);
}

// An initial guess at the optimum is kept: nothing can beat its value 0.
TEST(Lshade, InitialGuessAtTheOptimumIsKept) {
  const Point c = {0.25, -0.75};
  const LshadeResult r =
      lshade_minimize(lazy(shifted_sphere(c)), box(2, -2.0, 2.0), full_budget(500, 3), {c});
  EXPECT_EQ(r.best_x, c);
  EXPECT_EQ(r.best_value, 0.0);
}

// The stall rule (stall_generations): ends a run once the best value has not improved by more
// than stop_relative_spread (relative) for that many generations. On a sphere + 10 it ends long
// before the budget (a correct relative rule; the spread rule alone would run much longer).
TEST(Lshade, StallRuleEndsARunWithPositiveValues) {
  const auto sphere = shifted_sphere({0.5, 0.5, 0.5});
  LshadeOptions o = full_budget(20000, 1);
  o.stop_relative_spread = 1e-3;
  o.stall_generations = 5;
  const LshadeResult r =
      lshade_minimize(lazy([&](const Point& x) { return sphere(x) + 10.0; }), box(3, -3.0, 3.0), o);
  EXPECT_LT(r.generations, 50);
  EXPECT_LT(r.best_value, 10.0 + 0.1);
}

// Differential evolution compares values only by their differences, so sphere + 10 and
// sphere - 10 are searched alike, and a relative rule with the same resolution (1e-3 of |best|,
// 0.01 here) stops both at the same generation (give or take rounding of the two sums). Written
// as best_after < best_before * (1 - stop_relative_spread), the rule counted every generation of
// a negative best as an improvement: the run with -10 never stalled and ended by the spread rule
// instead (553 generations against 11, measured). The IQC analysis minimises gamma > 0 and was
// not affected (its threshold is computed as before, bit for bit).
TEST(Lshade, StallRuleIsTheSameForNegativeValues) {
  const auto sphere = shifted_sphere({0.5, 0.5, 0.5});
  LshadeOptions o = full_budget(20000, 1);
  o.stop_relative_spread = 1e-3;
  o.stall_generations = 5;
  const LshadeResult up =
      lshade_minimize(lazy([&](const Point& x) { return sphere(x) + 10.0; }), box(3, -3.0, 3.0), o);
  const LshadeResult down =
      lshade_minimize(lazy([&](const Point& x) { return sphere(x) - 10.0; }), box(3, -3.0, 3.0), o);
  EXPECT_NEAR(down.generations, up.generations, 2);
}

// Deb's feasibility rule: the objective sum x_j^2 has a value only in a ball of radius 0.05 about
// c, a 5e-8 share of the box [-1, 1]^5 that no sampling of a 20000-evaluation budget would hit.
// Reporting the distance to the ball as the violation, L-SHADE walks into it and ends at the
// constrained optimum, the ball's point nearest the origin, c (1 - r / |c|), with the value
// (|c| - r)^2 (near it: the lazy search is slow on a curved boundary). Without the violation it
// never finds a value.
LazyObjective ball_constrained(const Point& c, double r, bool report_violation) {
  return [c, r, report_violation](const Point& x, const LazyValue& parent) {
    double d2 = 0.0, f = 0.0;
    for (std::size_t j = 0; j < x.size(); ++j) {
      d2 += (x[j] - c[j]) * (x[j] - c[j]);
      f += x[j] * x[j];
    }
    LazyValue v;
    const double outside = std::sqrt(d2) - r;
    if (outside > 0.0) {
      if (report_violation && !std::isfinite(parent.value)) v.violation = outside;
      return v;
    }
    v.beats = !parent.beats || f < parent.value;
    v.value = f;
    return v;
  };
}

TEST(Lshade, FeasibilityRuleLeadsTheSearchIntoASmallFeasibleSet) {
  const Point c = {0.6, -0.4, 0.5, 0.3, -0.5};
  const double r = 0.05;
  double norm = 0.0;
  for (double cj : c) norm += cj * cj;
  norm = std::sqrt(norm);
  const double optimum = (norm - r) * (norm - r);
  for (int seed = 1; seed <= 3; ++seed) {
    const LshadeResult with_rule =
        lshade_minimize(ball_constrained(c, r, true), box(5, -1.0, 1.0), full_budget(20000, seed));
    ASSERT_TRUE(std::isfinite(with_rule.best_value)) << "seed " << seed;
    std::printf("[ measured ] seed %d: f = %.9f against the constrained optimum %.9f\n", seed,
                with_rule.best_value, optimum);
    // Within 1 % of the objective's range over the ball, (|c| + r)^2 - (|c| - r)^2 = 4 |c| r, of
    // the optimum, and within a tenth of the radius of its point.
    EXPECT_NEAR(with_rule.best_value, optimum, 0.04 * norm * r) << "seed " << seed;
    for (std::size_t j = 0; j < c.size(); ++j)
      EXPECT_NEAR(with_rule.best_x[j], c[j] * (1.0 - r / norm), 0.1 * r) << "seed " << seed;
    const LshadeResult without =
        lshade_minimize(ball_constrained(c, r, false), box(5, -1.0, 1.0), full_budget(20000, seed));
    EXPECT_FALSE(std::isfinite(without.best_value)) << "seed " << seed;
  }
}

// ---- compass polish ----------------------------------------------------------------------

PolishObjective polish_objective(Function f, std::atomic<long>* resolves = nullptr) {
  PolishObjective o;
  o.probe = [f](const Point& x, double level) {
    const double v = f(x);
    PolishProbe p;
    p.feasible = v < level;
    p.score = level - v;
    return p;
  };
  o.resolve = [f, resolves](const Point& x, double, const PolishProbe&, const LazyValue& parent) {
    if (resolves != nullptr) resolves->fetch_add(1, std::memory_order_relaxed);
    const double v = f(x);
    return LazyValue{v, v < parent.value, std::numeric_limits<double>::quiet_NaN()};
  };
  return o;
}

LshadeResult start_at(const Function& f, Point x) {
  LshadeResult s;
  s.best_value = f(x);
  s.best_x = std::move(x);
  return s;
}

// The smallest step the polish tries: initial_step halved until below min_step, times the box
// width (the default coordinates).
double final_step(const PolishOptions& o, double width) {
  double h = o.initial_step;
  while (h * 0.5 >= o.min_step) h *= 0.5;
  return h * width;
}

TEST(CompassPolish, ReachesTheOptimumOfASeparableQuadraticToHalfItsFinalStep) {
  const Point c = {0.3, -0.2, 0.55};
  const auto f = shifted_sphere(c);
  PolishOptions o;
  o.max_iterations = 200;
  o.threads = 1;
  std::atomic<long> resolves{0};
  const LshadeResult r = compass_polish(polish_objective(f, &resolves), box(3, -1.0, 1.0),
                                        start_at(f, {-0.5, 0.5, 0.0}), o);
  const double step = final_step(o, 2.0);
  std::printf("[ measured ] polish: |x - c|_inf = %.3e (final step %.3e), %d iterations\n",
              max_abs_difference(r.best_x, c), step, r.generations);
  EXPECT_LT(r.generations, o.max_iterations) << "ended by the step size";
  // No coordinate step of size `step` improves: each coordinate is within step/2 of the optimum
  // (plus the relative tolerance of the comparison, far below).
  EXPECT_LE(max_abs_difference(r.best_x, c), 0.5 * step + 1e-9);
  EXPECT_EQ(r.best_value, f(r.best_x));
  EXPECT_LE(resolves.load(), static_cast<long>(o.resolve) * r.generations);
}

// The combined step: from (0.8, ..., 0.8) towards the optimum 0 of sum x_j^2 in [-1, 1]^8, with
// steps 0.2 (initial_step 0.1 of the width 2). Every axis step wins at once, so each iteration
// moves every coordinate by at least one step towards 0 (the combined step, or the pattern move
// repeating it) until it is there: four iterations end at the optimum. One axis at a time
// (combine off), four iterations move at most four coordinates, leaving at least 4 * 0.8^2.
TEST(CompassPolish, TakesEveryWinningAxisStepAtOnce) {
  const auto f = shifted_sphere(Point(8, 0.0));
  PolishOptions o;
  o.max_iterations = 4;
  o.threads = 1;
  std::atomic<long> resolves{0};
  const LshadeResult r = compass_polish(polish_objective(f, &resolves), box(8, -1.0, 1.0),
                                        start_at(f, Point(8, 0.8)), o);
  EXPECT_LE(r.generations, 4);
  EXPECT_LT(r.best_value, 1e-24);
  EXPECT_LE(resolves.load(), static_cast<long>(o.resolve) * r.generations);
  o.combine = false;
  const LshadeResult one_axis =
      compass_polish(polish_objective(f), box(8, -1.0, 1.0), start_at(f, Point(8, 0.8)), o);
  EXPECT_GE(one_axis.best_value, 4.0 * 0.64 - 1e-12);
}

TEST(CompassPolish, EndsAtTheProjectionOfAnOptimumOutsideTheBox) {
  const Point c = {1.7, 0.1, -0.3};  // outside [-1, 1] in its first coordinate
  const auto f = shifted_sphere(c);
  PolishOptions o;
  o.max_iterations = 200;
  o.threads = 1;
  const LshadeResult r =
      compass_polish(polish_objective(f), box(3, -1.0, 1.0), start_at(f, {0.0, 0.0, 0.0}), o);
  EXPECT_EQ(r.best_x[0], 1.0) << "clamped onto the bound exactly";
  EXPECT_LE(std::abs(r.best_x[1] - c[1]), 0.5 * final_step(o, 2.0) + 1e-9);
  EXPECT_LE(std::abs(r.best_x[2] - c[2]), 0.5 * final_step(o, 2.0) + 1e-9);
  // The constrained optimum value (1.7 - 1)^2 = 0.49, up to the coordinate errors above.
  EXPECT_NEAR(r.best_value, 0.49, 2.0 * std::pow(0.5 * final_step(o, 2.0), 2) + 1e-12);
}

// f = u^2 + 100 v^2 in axes rotated by 30 degrees: given the rotated axes as a coordinate system,
// the polish steps along the valley and ends within half a step of the optimum in those axes.
TEST(CompassPolish, UsesTheCoordinateSystemsItIsGiven) {
  const double a = std::numbers::pi / 6.0, ca = std::cos(a), sa = std::sin(a);
  const Point c = {0.2, -0.1};
  const Function f = [&](const Point& x) {
    const double dx = x[0] - c[0], dy = x[1] - c[1];
    const double u = ca * dx + sa * dy, v = -sa * dx + ca * dy;
    return u * u + 100.0 * v * v;
  };
  PolishCoordinates rotated;
  rotated.to_linear = [&](const Point& theta, Point& y, Point& scale) {
    y = {ca * theta[0] + sa * theta[1], -sa * theta[0] + ca * theta[1]};
    scale = {1.0, 1.0};
  };
  rotated.to_theta = [&](const Point& y, Point& theta) {
    theta = {ca * y[0] - sa * y[1], sa * y[0] + ca * y[1]};
    return true;
  };
  PolishOptions o;
  o.max_iterations = 400;
  o.threads = 1;
  const LshadeResult r = compass_polish(polish_objective(f), box(2, -1.0, 1.0),
                                        start_at(f, {-0.6, 0.7}), o, {rotated});
  const double step = final_step(o, 1.0);
  const double du = ca * (r.best_x[0] - c[0]) + sa * (r.best_x[1] - c[1]);
  const double dv = -sa * (r.best_x[0] - c[0]) + ca * (r.best_x[1] - c[1]);
  EXPECT_LT(r.generations, o.max_iterations);
  EXPECT_LE(std::abs(du), 0.5 * step + 1e-9);
  EXPECT_LE(std::abs(dv), 0.5 * step + 1e-9);
}

TEST(CompassPolish, SameResultForAnyThreadCount) {
  const auto f = rosenbrock;
  const auto run = [&](int threads) {
    PolishOptions o;
    o.threads = threads;
    return compass_polish(polish_objective(f), box(3, -2.0, 2.0), start_at(f, {0.6, 0.2, -0.4}), o);
  };
  const LshadeResult one = run(1);
  EXPECT_LT(one.best_value, f({0.6, 0.2, -0.4})) << "the polish improves the start";
  for (int threads : {2, 3}) {
    const LshadeResult t = run(threads);
    EXPECT_EQ(one.best_x, t.best_x) << threads << " threads";
    EXPECT_EQ(one.best_value, t.best_value) << threads << " threads";
    EXPECT_EQ(one.generations, t.generations) << threads << " threads";
  }
}

// Ctrl-C (common/interrupt.hpp): both searches end at their next check once the flag is raised,
// with the best point found so far; the objective raises SIGINT itself at its 60th evaluation.
TEST(Lshade, BothSearchesStopSoonAfterCtrlC) {
  const auto f = shifted_sphere({0.5, -0.5, 0.25});
  // A guard per search: after a first Ctrl-C the handler gives the next one its default action.
  std::optional<InterruptGuard> guard;
  guard.emplace();
  InterruptGuard::reset();
  std::atomic<long> evaluated{0};
  const Function raising = [&](const Point& x) {
    if (evaluated.fetch_add(1) + 1 == 60) std::raise(SIGINT);
    return f(x);
  };
  const LshadeResult g = lshade_minimize(lazy(raising), box(3, -2.0, 2.0), full_budget(20000, 5));
  EXPECT_TRUE(interrupt_requested());
  // The initial population (NP_init = 18 D = 54) and the generation the signal came in, of the
  // 20000 evaluations of the budget.
  EXPECT_LE(g.evaluations, 2 * 54) << "L-SHADE did not stop at Ctrl-C";
  EXPECT_EQ(g.best_value, f(g.best_x));

  PolishOptions o;
  o.max_iterations = 200;
  o.threads = 1;
  guard.reset();
  guard.emplace();
  InterruptGuard::reset();
  evaluated = 59;  // the polish's first evaluation raises the signal
  const LshadeResult p = compass_polish(polish_objective(raising), box(3, -2.0, 2.0),
                                        start_at(f, {-1.5, 1.5, 1.0}), o);
  EXPECT_TRUE(interrupt_requested());
  EXPECT_LE(p.generations, 1) << "the polish did not stop at Ctrl-C";
  EXPECT_EQ(p.best_value, f(p.best_x));
  InterruptGuard::reset();
}

// A Ctrl-C during the initial population: the members after it are never evaluated, and the
// count says so (it used to add the whole population).
TEST(Lshade, CtrlCInTheInitialPopulationCountsOnlyWhatWasEvaluated) {
  const auto f = shifted_sphere({0.5, -0.5, 0.25});
  InterruptGuard guard;
  InterruptGuard::reset();
  std::atomic<long> evaluated{0};
  const Function raising = [&](const Point& x) {
    if (evaluated.fetch_add(1) + 1 == 10) std::raise(SIGINT);
    return f(x);
  };
  const LshadeResult g = lshade_minimize(lazy(raising), box(3, -2.0, 2.0), full_budget(20000, 5));
  EXPECT_TRUE(interrupt_requested());
  EXPECT_LT(evaluated.load(), 54) << "the initial population (18 D = 54) went on after Ctrl-C";
  EXPECT_EQ(g.evaluations, evaluated.load());
  EXPECT_EQ(g.best_value, f(g.best_x));
  InterruptGuard::reset();
}

}  // namespace
}  // namespace hale::iqc
