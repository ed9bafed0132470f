// Robust bounds against independent truths: every sampled member of the uncertainty set, closed
// into the loop and measured exactly by its Gramian, stays below the bound; the bound is
// monotone in b, invariant under state coordinates and identical for the two bases (they span
// the same multipliers); the optimiser is deterministic for any thread count.
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>

#include "common/interrupt.hpp"
#include "iqc/analysis.hpp"
#include "iqc/gramian.hpp"
#include "iqc/multiplier.hpp"

namespace hale::iqc {
namespace {

constexpr double kSolverSlack = 1e-6;  // relative: the bound is verified, samples are exact
constexpr double kInvarianceTol = 2e-4;
constexpr double kBasisTol = 2e-4;
constexpr double kMonotoneSlack = 2e-3;  // optimiser tolerance between neighbouring b

// A lightly damped mode with the uncertainty at its input (w) and measured at v.
StateSpaceSample plant_sample(double t) {
  StateSpaceSample s;
  const double omega = 2.0 * (1.0 + 0.1 * t);
  s.A = (Eigen::MatrixXd(2, 2) << 0.0, 1.0, -omega * omega, -0.8).finished();
  s.B = (Eigen::MatrixXd(2, 2) << 0.0, 0.0, 1.0, 1.0).finished();  // [w d]
  s.C = (Eigen::MatrixXd(2, 2) << 0.0, 1.2, 1.0, 0.0).finished();  // [v; e]
  s.D = Eigen::MatrixXd::Zero(2, 2);
  return s;
}

LtvSystem test_plant() {
  std::vector<double> t;
  std::vector<StateSpaceSample> s;
  for (int k = 0; k <= 40; ++k) {
    t.push_back(0.1 * k);
    s.push_back(plant_sample(0.1 * k));
  }
  return LtvSystem(t, s);
}

AnalysisProblem problem(double b, BasisKind basis = BasisKind::kAllPass) {
  AnalysisProblem p;
  p.plant = test_plant();
  p.nw = 1;
  p.nv = 1;
  p.horizon = {0.0, 4.0};
  PdParameterisation pd;
  pd.reference = 0.3;
  p.uncertainty.add(make_dynamic_lti_block(1, 1, b, basis, 1, -1.0, pd));
  p.settings.optimizer.seed = 3;
  p.settings.optimizer.max_evaluations = 200;
  p.settings.optimizer.threads = 1;
  p.settings.final_rel_tol = 1e-6;
  return p;
}

// Closes w = Delta v with Delta = delta (static) or delta (s - a)/(s + a) (all-pass, norm |delta|).
LtvSystem closed_loop(const LtvSystem& G, double delta, double a) {
  std::vector<StateSpaceSample> out;
  const bool dynamic = a > 0.0;
  for (const auto& s : G.samples()) {
    const Eigen::MatrixXd Bw = s.B.col(0), Bd = s.B.col(1), Cv = s.C.row(0), Ce = s.C.row(1);
    const int n = 2 + (dynamic ? 1 : 0);
    StateSpaceSample c{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, 1),
                       Eigen::MatrixXd::Zero(1, n), Eigen::MatrixXd::Zero(1, 1)};
    // (s - a)/(s + a) = 1 - 2a/(s + a): w = delta (v - 2a xi), xi' = -a xi + v.
    c.A.topLeftCorner(2, 2) = s.A + delta * Bw * Cv;
    if (dynamic) {
      c.A.topRightCorner(2, 1) = -2.0 * a * delta * Bw;
      c.A.bottomLeftCorner(1, 2) = Cv;
      c.A(2, 2) = -a;
    }
    c.B.topRows(2) = Bd;
    c.C.leftCols(2) = Ce;
    out.push_back(c);
  }
  return LtvSystem(G.time_s(), out);
}

TEST(RobustBound, AboveEverySampledLowerBound) {
  const double b = 0.5;
  const AnalysisProblem p = problem(b);
  const AnalysisResult r = analyse(p);
  ASSERT_TRUE(r.feasible) << r.reason;
  double best_lower = 0.0;
  for (int i = 0; i <= 10; ++i) {
    const double delta = -b + 2.0 * b * i / 10.0;
    const LtvSystem cl = closed_loop(p.plant, delta, 0.0);
    const double g = nominal_gain_euclidean(cl, {0, 1, 0, 1}, p.horizon, {}).gamma;
    EXPECT_LE(g, r.gamma * (1.0 + kSolverSlack)) << "static delta " << delta;
    best_lower = std::max(best_lower, g);
  }
  for (double a : {0.3, 1.0, 3.0, 10.0})
    for (double sign : {-1.0, 1.0}) {
      const LtvSystem cl = closed_loop(p.plant, sign * b, a);
      const double g = nominal_gain_euclidean(cl, {0, 1, 0, 1}, p.horizon, {}).gamma;
      EXPECT_LE(g, r.gamma * (1.0 + kSolverSlack)) << "all-pass a " << a << " sign " << sign;
      best_lower = std::max(best_lower, g);
    }
  EXPECT_GE(r.gamma, r.nominal_gamma);
  std::printf(
      "[ measured ] b = %.2f: robust bound %.6g, best sampled lower bound %.6g "
      "(ratio %.4f), nominal %.6g, %ld Riccati solves, %.2f s\n",
      b, r.gamma, best_lower, r.gamma / best_lower, r.nominal_gamma, r.riccati_solves, r.seconds);
}

TEST(RobustBound, NonDecreasingInBound) {
  double previous = 0.0;
  for (double b : {0.0, 0.2, 0.4, 0.6}) {
    const AnalysisResult r = analyse(problem(b));
    ASSERT_TRUE(r.feasible) << "b = " << b << ": " << r.reason;
    EXPECT_GE(r.gamma, previous * (1.0 - kMonotoneSlack)) << "b = " << b;
    previous = r.gamma;
  }
  // For one fixed multiplier the condition is exactly monotone: a larger b only adds the
  // non-negative term b^2 |psi v|_X^2 to the supply that must be dissipated.
  const std::vector<double> theta = {0.2, -0.3, 0.4};
  double prev_fixed = 0.0;
  for (double b : {0.1, 0.3, 0.5}) {
    const AnalysisProblem p = problem(b);
    const auto r = gain_for_multiplier(p, extended_system(p), theta, 0.0, 1.0, {1e-6, 1e6, 200});
    ASSERT_TRUE(r.feasible);
    EXPECT_GE(r.gamma, prev_fixed);
    prev_fixed = r.gamma;
  }
}

TEST(RobustBound, InvariantUnderStateTransformation) {
  const AnalysisProblem p = problem(0.4);
  AnalysisProblem q = p;
  const Eigen::MatrixXd T = (Eigen::MatrixXd(2, 2) << 2.0, 0.7, -0.3, 0.5).finished();
  const Eigen::MatrixXd Ti = T.inverse();
  std::vector<StateSpaceSample> s;
  for (const auto& k : p.plant.samples()) s.push_back({T * k.A * Ti, T * k.B, k.C * Ti, k.D});
  q.plant = LtvSystem(p.plant.time_s(), s);
  const std::vector<double> theta = {0.1, 0.2, -0.5};
  const BisectionOptions tight{1e-7, 1e6, 300};
  const auto a = gain_for_multiplier(p, extended_system(p), theta, 0.0, 1.0, tight);
  const auto c = gain_for_multiplier(q, extended_system(q), theta, 0.0, 1.0, tight);
  ASSERT_TRUE(a.feasible && c.feasible);
  EXPECT_NEAR(a.gamma, c.gamma, kInvarianceTol * a.gamma);
}

// psi_allpass = T psi_lowpass with T_kj = binom(k, j) (2 rho)^j (expand ((s+rho)/(s-rho))^k =
// (1 + 2 rho/(s-rho))^k), so X_ap and X_lp = T' X_ap T are the same multiplier.
TEST(RobustBound, AllPassAndLowPassBasesAgree) {
  const double rho = -1.0, b = 0.4;
  const int nu = 2;
  const AnalysisProblem p = problem(b);
  const StateSpaceSample f_ap =
      make_dynamic_lti_block(1, 1, b, BasisKind::kAllPass, nu, rho, {})->filter();
  const StateSpaceSample f_lp =
      make_dynamic_lti_block(1, 1, b, BasisKind::kLowPass, nu, rho, {})->filter();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(nu + 1, nu + 1);
  for (int k = 0; k <= nu; ++k)
    for (int j = 0; j <= k; ++j)
      T(k, j) = std::tgamma(k + 1.0) / (std::tgamma(j + 1.0) * std::tgamma(k - j + 1.0)) *
                std::pow(2.0 * rho, j);
  const Eigen::MatrixXd X =
      (Eigen::MatrixXd(3, 3) << 1.0, 0.2, 0.1, 0.2, 0.6, -0.1, 0.1, -0.1, 0.3).finished() * 0.4;
  const Eigen::MatrixXd Xl = T.transpose() * X * T;
  auto M_of = [](const Eigen::MatrixXd& Xm) {
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6, 6);
    M.topLeftCorner(3, 3) = Xm;
    M.bottomRightCorner(3, 3) = -Xm;
    return M;
  };
  const ExtendedSizes sz{1, 1, 6, 1};
  auto gain = [&](const StateSpaceSample& f, const Eigen::MatrixXd& M) {
    const LtvSystem H = extend_system(p.plant, 1, 1, f);
    return bisect_gamma([&](double g) { return solve_rde(H, sz, M, g, p.metric, p.horizon, {}); },
                        0.0, 1.0, {1e-7, 1e6, 300});
  };
  const auto a = gain(f_ap, M_of(X));
  const auto l = gain(f_lp, M_of(Xl));
  ASSERT_TRUE(a.feasible && l.feasible);
  EXPECT_NEAR(a.gamma, l.gamma, kBasisTol * a.gamma);
}

TEST(RobustBound, SameResultForAnyThreadCount) {
  AnalysisProblem p1 = problem(0.5);
  AnalysisProblem p2 = problem(0.5);
  p2.settings.optimizer.threads = 2;
  const AnalysisResult a = analyse(p1);
  const AnalysisResult c = analyse(p2);
  EXPECT_EQ(a.gamma, c.gamma);  // bit-identical
  EXPECT_EQ(a.theta, c.theta);
  EXPECT_EQ(a.riccati_solves, c.riccati_solves);
}

// Static real parameter with D/G scalings and a sector-bounded nonlinearity: bounds above the
// sampled static gains of their sets.
TEST(RobustBound, StaticRealAndSectorClasses) {
  const double b = 0.5;
  AnalysisProblem p = problem(b);
  p.uncertainty = IqcMultiplier();
  PdParameterisation pd;
  pd.reference = 0.3;
  p.uncertainty.add(make_static_real_block(1, b, BasisKind::kAllPass, 1, -1.0, pd, 2.0));
  const AnalysisResult r = analyse(p);
  ASSERT_TRUE(r.feasible) << r.reason;
  AnalysisProblem dyn = problem(b);
  const AnalysisResult rd = analyse(dyn);
  // Static real parameters are a subset of the dynamic uncertainties: the bound can only be
  // tighter (up to the optimiser tolerance).
  EXPECT_LE(r.gamma, rd.gamma * (1.0 + kMonotoneSlack));
  for (int i = 0; i <= 10; ++i) {
    const double delta = -b + 2.0 * b * i / 10.0;
    const double g =
        nominal_gain_euclidean(closed_loop(p.plant, delta, 0.0), {0, 1, 0, 1}, p.horizon, {}).gamma;
    EXPECT_LE(g, r.gamma * (1.0 + kSolverSlack));
  }
  AnalysisProblem s = problem(b);
  s.uncertainty = IqcMultiplier();
  s.uncertainty.add(make_sector_block(1, 0.0, 0.5, pd));
  const AnalysisResult rs = analyse(s);
  ASSERT_TRUE(rs.feasible) << rs.reason;
  for (int i = 0; i <= 10; ++i) {
    const double k = 0.05 * i;  // linear gains inside the sector [0, 0.5]
    const double g =
        nominal_gain_euclidean(closed_loop(s.plant, k, 0.0), {0, 1, 0, 1}, s.horizon, {}).gamma;
    EXPECT_LE(g, rs.gamma * (1.0 + kSolverSlack));
  }
}

// A sweep over b (given out of order) is exactly non-decreasing in b (the uncertainty sets are
// nested), stays above every sampled static gain of each b, and is identical for 1 and 2 threads.
TEST(RobustBound, SweepNonDecreasingAndThreadIndependent) {
  const std::vector<double> bounds = {0.4, 0.0, 0.6, 0.2};
  AnalysisProblem one = problem(0.1);
  AnalysisProblem two = problem(0.1);
  two.settings.optimizer.threads = 2;
  const std::vector<AnalysisResult> a = sweep_bound(one, bounds);
  const std::vector<AnalysisResult> c = sweep_bound(two, bounds);
  ASSERT_EQ(a.size(), bounds.size());
  for (std::size_t k = 0; k < bounds.size(); ++k) {
    ASSERT_TRUE(a[k].feasible) << "b = " << bounds[k] << ": " << a[k].reason;
    EXPECT_EQ(a[k].gamma, c[k].gamma) << "b = " << bounds[k];  // bit-identical
    EXPECT_EQ(a[k].theta, c[k].theta);
    for (int i = 0; i <= 10; ++i) {
      const double delta = -bounds[k] + 2.0 * bounds[k] * i / 10.0;
      const double g =
          nominal_gain_euclidean(closed_loop(one.plant, delta, 0.0), {0, 1, 0, 1}, one.horizon, {})
              .gamma;
      EXPECT_LE(g, a[k].gamma * (1.0 + kSolverSlack)) << "b = " << bounds[k] << ", " << delta;
    }
  }
  // Increasing b: 0.0 (index 1), 0.2 (3), 0.4 (0), 0.6 (2).
  EXPECT_LE(a[1].gamma, a[3].gamma);
  EXPECT_LE(a[3].gamma, a[0].gamma);
  EXPECT_LE(a[0].gamma, a[2].gamma);
}

// The library's cheap lower bound closes the loop itself; this test closes it with its own code.
TEST(RobustBound, SampledLowerBoundIsTheBestClosedStaticLoop) {
  const double b = 0.5;
  const AnalysisProblem p = problem(b);
  const SampledLowerBound lower = sampled_lower_bound(p, 9);
  double best = 0.0;
  for (int i = 0; i < 9; ++i) {
    const double delta = -b + 2.0 * b * i / 8.0;
    best = std::max(
        best, nominal_gain_euclidean(closed_loop(p.plant, delta, 0.0), {0, 1, 0, 1}, p.horizon, {})
                  .gamma);
  }
  EXPECT_EQ(lower.samples, 9);
  EXPECT_NEAR(lower.gamma, best, 1e-9 * best);
  ASSERT_EQ(lower.deltas.size(), 1U);
  EXPECT_LE(std::abs(lower.deltas[0]), b);
}

// An optimiser confined to multipliers far too small (w nearly free) ends far above the sampled
// static members: it starts again, and a bound still far above them carries a warning. The same
// search on the full box is within the gap and neither restarts nor warns.
TEST(RobustBound, StuckOptimiserIsRestartedAndReported) {
  AnalysisProblem stuck = problem(0.5);
  PdParameterisation pd;
  pd.reference = 0.3;
  pd.log10_lower = -3.0;
  pd.log10_upper = -2.5;
  stuck.uncertainty = IqcMultiplier();
  stuck.uncertainty.add(make_dynamic_lti_block(1, 1, 0.5, BasisKind::kAllPass, 1, -1.0, pd));
  const AnalysisResult r = analyse(stuck);
  ASSERT_TRUE(r.feasible) << r.reason;
  EXPECT_GT(r.gamma, r.sampled_lower * (1.0 + stuck.settings.restart_gap));
  EXPECT_EQ(r.restarts, 1);
  EXPECT_FALSE(r.warning.empty());

  stuck.settings.restarts = 0;
  const AnalysisResult once = analyse(stuck);
  EXPECT_EQ(once.restarts, 0);
  EXPECT_FALSE(once.warning.empty());
  EXPECT_GT(once.riccati_solves, 0);
  EXPECT_LT(once.riccati_solves, r.riccati_solves);

  const AnalysisResult fine = analyse(problem(0.5));
  ASSERT_TRUE(fine.feasible);
  EXPECT_EQ(fine.restarts, 0);
  EXPECT_TRUE(fine.warning.empty()) << fine.warning;
  EXPECT_LE(fine.gamma, fine.sampled_lower * (1.0 + stuck.settings.restart_gap));
}

// optimizer.seeded_polish_only (the study's envelope): started at the optimum of a neighbouring
// problem, the polish alone does at least as well as the full search (L-SHADE and polish), within
// the search resolution, for fewer solves, and its bound stays above every sampled member of the
// set; a seed with no feasible gamma falls back to L-SHADE.
TEST(RobustBound, SeededPolishOnlyReachesTheFullSearchOptimum) {
  const AnalysisResult full = analyse(problem(0.5));
  const AnalysisResult neighbour = analyse(problem(0.45));
  ASSERT_TRUE(full.feasible && neighbour.feasible);
  AnalysisProblem p = problem(0.5);
  p.settings.seeded_polish_only = true;
  p.settings.seeds = {neighbour.theta};
  const AnalysisResult warm = analyse(p);
  ASSERT_TRUE(warm.feasible) << warm.reason;
  EXPECT_EQ(warm.optimizer_evaluations, 1) << "a population was drawn";
  EXPECT_EQ(warm.optimizer_generations, 0);
  EXPECT_LE(warm.gamma, full.gamma * (1.0 + 1e-3));
  EXPECT_GE(warm.gamma, warm.sampled_lower * (1.0 - kSolverSlack));
  EXPECT_LT(warm.riccati_solves, full.riccati_solves);
  std::printf(
      "[ measured ] polish from the b = 0.45 optimum: gamma %.7g (full search %.7g), "
      "%ld solves (full search %ld)\n",
      warm.gamma, full.gamma, warm.riccati_solves, full.riccati_solves);

  // A multiplier with no feasible gamma (the box's corners, tried in turn), as the seed.
  const std::vector<ParameterSpec> box = p.uncertainty.parameters();
  const LtvSystem H = extended_system(p);
  std::vector<double> infeasible;
  for (unsigned corner = 0; corner < (1U << box.size()) && infeasible.empty(); ++corner) {
    std::vector<double> theta(box.size());
    for (std::size_t j = 0; j < box.size(); ++j)
      theta[j] = ((corner >> j) & 1U) != 0 ? box[j].upper : box[j].lower;
    if (!gain_for_multiplier(p, H, theta, 0.0, 1.0, {1e-3, 1e6, 200}).feasible) infeasible = theta;
  }
  ASSERT_FALSE(infeasible.empty()) << "no corner of the box is infeasible";
  p.settings.seeds = {infeasible};
  const AnalysisResult fallback = analyse(p);
  ASSERT_TRUE(fallback.feasible) << fallback.reason;
  EXPECT_GT(fallback.optimizer_evaluations, 1) << "L-SHADE did not take over";
  EXPECT_GE(fallback.gamma, fallback.sampled_lower * (1.0 - kSolverSlack));
  // Another population than the full search's (its first member is the seed): the same optimum
  // to within what the optimiser reaches across seeds.
  EXPECT_NEAR(fallback.gamma, full.gamma, 5e-3 * full.gamma);
  std::printf("[ measured ] from an infeasible seed: gamma %.7g, %d evaluations\n", fallback.gamma,
              fallback.optimizer_evaluations);
}

// analyse_multiplier (the study's envelope, for the trajectories that do not decide it): one
// fixed multiplier's smallest feasible gamma. At the analysis's optimum it is the analysis's
// gamma (the same final search, to the final tolerance); at a neighbouring problem's optimum
// (b = 0.45, applied at b = 0.5) it is a guaranteed bound: at least every sampled static member of
// the set (exact Gramian gains), for a few solves. (Not necessarily at least the full search's
// gamma: the search is local, and stops 0.27 % above what a polish from this seed reaches, the
// test above.) A multiplier with no
// feasible gamma is no bound, with a reason.
TEST(RobustBound, OneFixedMultiplierGivesABoundAboveTheOptimum) {
  const AnalysisProblem p = problem(0.5);
  const AnalysisResult full = analyse(p);
  const AnalysisResult neighbour = analyse(problem(0.45));
  ASSERT_TRUE(full.feasible && neighbour.feasible);
  const AnalysisResult same = analyse_multiplier(p, full.theta, full.gamma);
  ASSERT_TRUE(same.feasible) << same.reason;
  EXPECT_NEAR(same.gamma, full.gamma, p.settings.final_rel_tol * full.gamma);
  EXPECT_EQ(same.nominal_gamma, full.nominal_gamma);
  const AnalysisResult near = analyse_multiplier(p, neighbour.theta, neighbour.gamma);
  ASSERT_TRUE(near.feasible) << near.reason;
  const SampledLowerBound lower = sampled_lower_bound(p, 9);
  EXPECT_GE(near.gamma, lower.gamma * (1.0 - kSolverSlack));
  EXPECT_NEAR(near.bound, near.gamma * p.disturbance_norm, 1e-15 * near.bound);
  EXPECT_LT(near.riccati_solves, 30);
  EXPECT_EQ(near.theta, neighbour.theta);
  std::printf(
      "[ measured ] the b = 0.45 optimum at b = 0.5: gamma %.7g (optimum %.7g), %ld solves\n",
      near.gamma, full.gamma, near.riccati_solves);
  // A corner of the box with no feasible gamma.
  const std::vector<ParameterSpec> box = p.uncertainty.parameters();
  const LtvSystem H = extended_system(p);
  for (unsigned corner = 0; corner < (1U << box.size()); ++corner) {
    std::vector<double> theta(box.size());
    for (std::size_t j = 0; j < box.size(); ++j)
      theta[j] = ((corner >> j) & 1U) != 0 ? box[j].upper : box[j].lower;
    if (gain_for_multiplier(p, H, theta, 0.0, 1.0, {1e-3, 1e6, 200}).feasible) continue;
    const AnalysisResult none = analyse_multiplier(p, theta, full.gamma);
    EXPECT_FALSE(none.feasible);
    EXPECT_FALSE(none.reason.empty());
    return;
  }
  ADD_FAILURE() << "no corner of the box is infeasible";
}

// 100000 threads (beyond what the OpenMP runtime can create) are bounded by the members and the
// processors: the same bound as one thread.
TEST(RobustBound, AbsurdThreadCountIsBounded) {
  AnalysisProblem p = problem(0.3);
  p.settings.optimizer.max_evaluations = 60;
  const AnalysisResult one = analyse(p);
  p.settings.optimizer.threads = 100000;
  const AnalysisResult many = analyse(p);
  ASSERT_TRUE(one.feasible);
  EXPECT_EQ(many.gamma, one.gamma);
  EXPECT_EQ(many.riccati_solves, one.riccati_solves);
}

TEST(RobustBound, LargeBoundIsInfeasibleWithReason) {
  const AnalysisResult r = analyse(problem(20.0));
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.reason.empty());
}

}  // namespace
}  // namespace hale::iqc

namespace hale::iqc {
namespace {

// An analysis stopped by Ctrl-C is no bound: infeasible with the reason "interrupted" (that the
// searches themselves stop at the signal is Lshade.BothSearchesStopSoonAfterCtrlC).
TEST(RobustBound, CtrlCGivesNoBoundButTheReason) {
  const InterruptGuard guard;
  InterruptGuard::reset();
  std::raise(SIGINT);
  const AnalysisResult r = analyse(problem(0.5));
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.reason, "interrupted");
  EXPECT_EQ(r.riccati_solves, 0);
  InterruptGuard::reset();
  EXPECT_TRUE(analyse(problem(0.5)).feasible);
}

}  // namespace
}  // namespace hale::iqc
