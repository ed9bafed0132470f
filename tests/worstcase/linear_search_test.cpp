// The search's parts against independent truths: the wind basis against quadrature, the sphere
// ascent against the exact worst case of an LTV system (Gramian and adjoint), the linear lower
// bound against the IQC bound above it and the engine's own sampled static members below it,
// and the closure with an all-pass Delta against the closed loop written out by hand.
#include "worstcase/linear_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "iqc/analysis.hpp"
#include "iqc/gramian.hpp"
#include "iqc/multiplier.hpp"
#include "worstcase/ascent.hpp"
#include "worstcase/disk_delta.hpp"
#include "worstcase/wind_basis.hpp"

namespace hale::worstcase {
namespace {

// A lightly damped mode whose frequency stiffens along the horizon; uncertainty at its input (w),
// measured at v; the disturbance d enters with w, e is the position.
iqc::StateSpaceSample plant_sample(double t) {
  iqc::StateSpaceSample s;
  const double omega = 2.0 * (1.0 + 0.1 * t);
  s.A = (Eigen::MatrixXd(2, 2) << 0.0, 1.0, -omega * omega, -0.8).finished();
  s.B = (Eigen::MatrixXd(2, 2) << 0.0, 0.0, 1.0, 1.0).finished();  // [w d]
  s.C = (Eigen::MatrixXd(2, 2) << 0.0, 1.2, 1.0, 0.0).finished();  // [v; e]
  s.D = Eigen::MatrixXd::Zero(2, 2);
  return s;
}

iqc::AnalysisProblem problem(double b) {
  std::vector<double> t;
  std::vector<iqc::StateSpaceSample> s;
  for (int k = 0; k <= 40; ++k) {
    t.push_back(0.1 * k);
    s.push_back(plant_sample(0.1 * k));
  }
  iqc::AnalysisProblem p;
  p.plant = iqc::LtvSystem(t, s);
  p.nw = 1;
  p.nv = 1;
  p.horizon = {0.0, 4.0};
  p.disturbance_norm = 0.7;
  iqc::PdParameterisation pd;
  pd.reference = 0.3;
  p.uncertainty.add(iqc::make_dynamic_lti_block(1, 1, b, iqc::BasisKind::kAllPass, 1, -1.0, pd));
  p.settings.optimizer.seed = 3;
  p.settings.optimizer.max_evaluations = 200;
  p.settings.optimizer.threads = 1;
  p.settings.final_rel_tol = 1e-6;
  return p;
}

TEST(WindBasis, NormIsTheL2NormOfTheSignalAndProjectionKeepsItsSpan) {
  const WindBasis basis(1.0, 5.0, 9);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Eigen::VectorXd c(9);
  for (Eigen::Index i = 0; i < c.size(); ++i) c(i) = normal(rng);
  // Midpoint quadrature of the piecewise-linear signal's square.
  const int n = 200000;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double v = basis.value(c, 1.0 + 4.0 * (k + 0.5) / n);
    sum += v * v * 4.0 / n;
  }
  EXPECT_NEAR(basis.l2_norm(c), std::sqrt(sum), 1e-8 * std::sqrt(sum));
  iqc::Signal s;
  s.values.resize(1601, 1);
  for (int k = 0; k <= 1600; ++k) {
    s.times_s.push_back(1.0 + 4.0 * k / 1600.0);
    s.values(k, 0) = basis.value(c, s.times_s.back());
  }
  EXPECT_LT((basis.project(s) - c).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(basis.l2_norm(basis.to_sphere(c, 0.3)), 0.3, 1e-15);
}

// The ascent, started from a constant wind and told nothing of the worst case, reaches 0.99 of
// the exact nominal gain on the L2 ball (the linear objective: one step is the optimum of the
// basis, which is within 1 % of the continuous worst case at 41 nodes over 4 s).
TEST(SphereAscent, ReachesTheExactNominalWorstCaseOfAnLtvSystem) {
  const iqc::AnalysisProblem p = problem(0.0);
  iqc::LtvSystem closed;
  ASSERT_TRUE(close_with_delta(p, {}, closed));
  const double exact =
      iqc::nominal_gain_euclidean(closed, {0, 1, 0, 1}, p.horizon, p.settings.gramian).gamma;
  const WindBasis basis(p.horizon.t0_s, p.horizon.tf_s, 41);
  const auto f = [&](const Eigen::VectorXd& c) {
    return simulate_final_output(closed, p.horizon, basis, c);
  };
  const BatchObjective batch = [&](const std::vector<Eigen::VectorXd>& cs) {
    return evaluate_batch(f, cs, 2);
  };
  const Eigen::VectorXd start = basis.to_sphere(Eigen::VectorXd::Ones(41), 1.0);
  const AscentResult r = sphere_ascent(batch, basis, 1.0, start, f(start), {});
  EXPECT_GE(r.value, 0.99 * exact);
  EXPECT_LE(r.value, exact * (1.0 + 1e-6));  // no signal of unit norm does better
  EXPECT_NEAR(basis.l2_norm(r.point), 1.0, 1e-12);
  // Same result with one thread, bit for bit.
  const BatchObjective single = [&](const std::vector<Eigen::VectorXd>& cs) {
    return evaluate_batch(f, cs, 1);
  };
  const AscentResult r1 = sphere_ascent(single, basis, 1.0, start, f(start), {});
  EXPECT_EQ(r1.value, r.value);
  EXPECT_EQ(r1.point, r.point);
}

// The worst wind of a closed loop replayed in the linear simulation gives its exact gain.
TEST(LinearSearch, WorstWindOfAClosedLoopGivesItsGain) {
  const iqc::AnalysisProblem p = problem(0.4);
  const DiskDelta delta{true, -0.4, 1.5};
  const double gain = closed_loop_gain(p, delta);
  const iqc::Signal w = worst_wind(p, delta, 2001);
  const WindBasis basis(p.horizon.t0_s, p.horizon.tf_s, 401);
  const Eigen::VectorXd c = basis.project(w);
  iqc::LtvSystem closed;
  ASSERT_TRUE(close_with_delta(p, delta, closed));
  EXPECT_NEAR(basis.l2_norm(c), p.disturbance_norm, 1e-3 * p.disturbance_norm);
  EXPECT_NEAR(simulate_final_output(closed, p.horizon, basis, c), gain * p.disturbance_norm,
              2e-3 * gain * p.disturbance_norm);
}

TEST(LinearSearch, LowerBoundLiesBetweenTheSampledStaticMembersAndTheIqcBound) {
  for (const double b : {0.2, 0.5}) {
    const iqc::AnalysisProblem p = problem(b);
    const iqc::AnalysisResult upper = iqc::analyse(p);
    ASSERT_TRUE(upper.feasible) << upper.reason;
    const iqc::SampledLowerBound sampled = iqc::sampled_lower_bound(p, 9);
    const LinearLowerBound lower = linear_lower_bound(p, b);
    EXPECT_NEAR(lower.best_static.gamma, sampled.gamma, 1e-6 * sampled.gamma) << b;
    EXPECT_GE(lower.best.gamma, sampled.gamma * (1.0 - 1e-12)) << b;
    EXPECT_LE(lower.best.gamma, upper.gamma * (1.0 + 1e-6)) << b;
    EXPECT_NEAR(lower.bound, lower.best.gamma * p.disturbance_norm, 1e-15);
  }
}

// The closure with an all-pass Delta, against the loop written out for D = 0 (v = Cv x):
// [x; q]' = [A + Bw Dq Cv, Bw Cq; Bq Cv, Aq] [x; q] + [Bd; 0] d.
TEST(DiskDelta, AllPassClosureMatchesTheLoopWrittenOut) {
  const iqc::AnalysisProblem p = problem(0.5);
  const DiskDelta delta{true, 0.5, 2.0};
  iqc::LtvSystem closed;
  ASSERT_TRUE(close_with_delta(p, delta, closed));
  const iqc::StateSpaceSample s = plant_sample(1.0);
  const double a = 2.0, g = 0.5;
  Eigen::MatrixXd A(3, 3);
  A.topLeftCorner(2, 2) = s.A + s.B.col(0) * g * s.C.row(0);
  A.topRightCorner(2, 1) = s.B.col(0) * (-2.0 * a * g);
  A.bottomLeftCorner(1, 2) = s.C.row(0);
  A(2, 2) = -a;
  const iqc::StateSpaceSample c = closed.at(1.0);
  EXPECT_LT((c.A - A).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((c.B.topRows(2) - s.B.col(1)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(c.B(2, 0), 0.0);
  EXPECT_LT((c.C.leftCols(2) - s.C.row(1)).cwiseAbs().maxCoeff(), 1e-15);
  // |Delta(jw)| = |g| at every frequency (all-pass): the family lies on the disk's boundary.
  const iqc::StateSpaceSample d = delta_state_space(delta);
  for (const double w : {0.1, 1.0, 10.0}) {
    const std::complex<double> jw(0.0, w);
    const std::complex<double> value = d.D(0, 0) + d.C(0, 0) * d.B(0, 0) / (jw - d.A(0, 0));
    EXPECT_NEAR(std::abs(value), 0.5, 1e-14);
  }
}

}  // namespace
}  // namespace hale::worstcase
