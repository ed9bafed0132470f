// Balanced reduction with a constant projection (linearize/model_reduction.hpp,
// balanced_coordinates and reduce_in_balanced_coordinates; linearize/ltv_model.hpp,
// observability_integral) against independent truths:
// - on seeded random stable LTI models with the infinite-horizon Gramians (Lyapunov equations
//   solved by a Kronecker-product LU here), the singular values are sqrt(eig(PQ)) (Eigen's
//   general eigensolver), the kept coordinates are balanced (T^-1 P T^-T = T' Q T = diag(sigma)),
//   and the H-infinity error of the truncated and of the residualised model lies between
//   sigma_{r+1} and 2 (sigma_{r+1} + ... + sigma_n), the classical bounds of balanced truncation
//   and of the balanced singular perturbation; the residualised model keeps the DC gain;
// - the observability integral of an LTI model equals the closed form of its final-time and
//   running parts (matrix exponentials and Kronecker-product Lyapunov solves);
// - an LTV model with a second-order input-output part and two states it cannot show (one not
//   reached, one not seen), mixed by a random constant transformation, is reduced to order 2
//   exactly by both eliminations (simulated responses of full and reduced).
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "common/random.hpp"
#include "linearize/ltv_model.hpp"
#include "linearize/model_reduction.hpp"
#include "tests/support/named_state_space.hpp"
#include "tests/support/random_matrices.hpp"

namespace hale::linearize {
namespace {

using hale::testing::gaussian;
using hale::testing::named;

constexpr double kBalancedTol = 1e-8;       // balanced Gramians, relative to sigma_1
constexpr double kDcRelTol = 1e-9;          // DC gain kept by residualisation
constexpr double kBoundSlack = 1e-6;        // frequency sweep below the true H-infinity norm
constexpr double kIntegralRelTol = 2e-4;    // trapezoidal rule over the integrator's steps (2.5e-5)
constexpr double kExactResponseTol = 1e-6;  // two simulations at rel_tol 1e-10, relative to peak

// X with K X + X K' = R, by the Kronecker form (I (x) K + K (x) I) vec X = vec R.
Eigen::MatrixXd lyapunov(const Eigen::MatrixXd& k, const Eigen::MatrixXd& r) {
  const Eigen::Index n = k.rows();
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      big.block(i * n, j * n, n, n) += id(i, j) * k;
      big.block(i * n, j * n, n, n) += k(i, j) * id;
    }
  const Eigen::VectorXd x =
      big.fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(r.data(), n * n));
  return Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
}

// A stable random model whose eigenvalues spread over a decade (so that the singular values
// decay and the bounds are not trivial).
StateSpace random_stable(RandomEngine& rng, int n, int nu, int ny) {
  Eigen::MatrixXd a = gaussian(rng, n, n);
  a.diagonal().array() -= a.eigenvalues().real().maxCoeff() + 0.3;
  for (int i = 0; i < n; ++i) a.row(i) *= 1.0 + 0.5 * i;
  a.diagonal().array() -= std::max(0.0, a.eigenvalues().real().maxCoeff() + 0.1);
  return named(a, gaussian(rng, n, nu), gaussian(rng, ny, n), Eigen::MatrixXd::Zero(ny, nu));
}

bool stable(const Eigen::MatrixXd& a) { return a.eigenvalues().real().maxCoeff() < 0.0; }

// sup_w of the largest singular value of G1(jw) - G2(jw) on a fine logarithmic sweep.
double hinf_difference(const StateSpace& g1, const StateSpace& g2) {
  double peak = 0.0;
  for (int i = 0; i <= 4000; ++i) {
    const double w = i == 0 ? 0.0 : std::pow(10.0, -3.0 + 6.0 * i / 4000.0);
    const Eigen::MatrixXcd e = g1.response({0.0, w}) - g2.response({0.0, w});
    peak = std::max(peak, Eigen::JacobiSVD<Eigen::MatrixXcd>(e).singularValues()(0));
  }
  return peak;
}

Eigen::MatrixXd dc_gain(const StateSpace& m) { return m.d - m.c * m.a.fullPivLu().solve(m.b); }

LtvModel constant_ltv(const StateSpace& m) {
  LtvModel l;
  l.time_s = {0.0, 1.0};
  l.models = {m, m};
  return l;
}

std::vector<int> all_states(int n) {
  std::vector<int> v;
  for (int i = 0; i < n; ++i) v.push_back(i);
  return v;
}

TEST(BalancedReduction, LtiModelsMeetTheClassicalBoundsOfBalancedTruncation) {
  RandomEngine rng = make_engine(17, 0, RandomStream::kSampling);
  int models = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 5 + trial % 4, kept = 2 + trial % 3;
    const StateSpace m = random_stable(rng, n, 1 + trial % 2, 1 + (trial / 2) % 2);
    ASSERT_TRUE(stable(m.a));
    ++models;
    const Eigen::MatrixXd p = lyapunov(m.a, -m.b * m.b.transpose());
    const Eigen::MatrixXd q = lyapunov(m.a.transpose(), -m.c.transpose() * m.c);
    const BalancedCoordinates bc = balanced_coordinates(p, q, kept);
    ASSERT_EQ(bc.kept, kept);
    EXPECT_LT((bc.from_model * bc.to_model - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-9);

    // Hankel singular values: square roots of the eigenvalues of P Q.
    Eigen::VectorXd truth = (p * q).eigenvalues().real().cwiseMax(0.0).cwiseSqrt();
    std::sort(truth.data(), truth.data() + n, std::greater<>());
    const double s1 = truth(0);
    for (int i = 0; i < n; ++i) EXPECT_NEAR(bc.singular_values(i), truth(i), 1e-8 * s1);

    // The kept coordinates are balanced: both Gramians diag(sigma) there.
    const Eigen::MatrixXd t1 = bc.to_model.leftCols(kept);
    const Eigen::MatrixXd w1t = bc.from_model.topRows(kept);
    const Eigen::MatrixXd sigma = truth.head(kept).asDiagonal();
    EXPECT_LT((w1t * p * w1t.transpose() - sigma).cwiseAbs().maxCoeff(), kBalancedTol * s1);
    EXPECT_LT((t1.transpose() * q * t1 - sigma).cwiseAbs().maxCoeff(), kBalancedTol * s1);

    const double tail = truth.tail(n - kept).sum();
    for (BalancedElimination how :
         {BalancedElimination::kTruncate, BalancedElimination::kResidualise}) {
      const StateSpace r =
          reduce_in_balanced_coordinates(constant_ltv(m), all_states(n), bc, how).models.front();
      ASSERT_EQ(r.nx(), kept);
      EXPECT_TRUE(stable(r.a)) << "balanced reductions of a stable model are stable";
      const double error = hinf_difference(m, r);
      EXPECT_LE(error, 2.0 * tail * (1.0 + kBoundSlack)) << "trial " << trial;
      EXPECT_GE(error, truth(kept) * (1.0 - 1e-3)) << "trial " << trial;
      if (how == BalancedElimination::kResidualise) {
        const Eigen::MatrixXd g = dc_gain(m);
        EXPECT_LT((dc_gain(r) - g).norm(), kDcRelTol * std::max(g.norm(), 1.0));
      }
    }
  }
  EXPECT_EQ(models, 12);
}

TEST(BalancedReduction, ObservabilityIntegralOfAnLtiModelIsItsClosedForm) {
  RandomEngine rng = make_engine(23, 0, RandomStream::kSampling);
  const int n = 4;
  const StateSpace m = random_stable(rng, n, 1, 3);
  const double t0 = 0.5, tf = 3.0, h = tf - t0;
  iqc::LtvSystem sys({t0, tf}, {{m.a, m.b, m.c, m.d}, {m.a, m.b, m.c, m.d}});
  // Output 0 at the final time (weight 2), outputs 1 and 2 running (weights 0.5 and 3).
  const ObservabilityIntegral oi =
      observability_integral(sys, {0}, {2.0}, {1, 2}, {0.5, 3.0}, t0, tf, 1e-8);
  ASSERT_TRUE(oi.ok) << oi.reason;
  // Final part: Q(t) = e^{A's} Cf'Cf e^{As}, s = T - t; its integral X over s in [0, h] solves
  // A'X + XA = e^{A'h} Cf'Cf e^{Ah} - Cf'Cf.
  const Eigen::MatrixXd cf = 2.0 * m.c.row(0);
  const Eigen::MatrixXd e = (m.a * h).exp();
  const Eigen::MatrixXd kf = cf.transpose() * cf;
  const Eigen::MatrixXd x_final = lyapunov(m.a.transpose(), e.transpose() * kf * e - kf);
  // Running part: Q(t) = Y(s), the integral to s of e^{A'u} Cr'Cr e^{Au}; Y solves the same
  // equation with s, and its integral Z over [0, h] solves A'Z + ZA = Y(h) - h Cr'Cr.
  Eigen::MatrixXd cr(2, n);
  cr << 0.5 * m.c.row(1), 3.0 * m.c.row(2);
  const Eigen::MatrixXd kr = cr.transpose() * cr;
  const Eigen::MatrixXd y_h = lyapunov(m.a.transpose(), e.transpose() * kr * e - kr);
  const Eigen::MatrixXd z = lyapunov(m.a.transpose(), y_h - h * kr);
  const Eigen::MatrixXd truth = x_final + z;
  EXPECT_LT((oi.gramian_integral - truth).norm(), kIntegralRelTol * truth.norm())
      << oi.gramian_integral << "\n\n"
      << truth;
}

// x = M [z; a; b]: z (2 states) carries u to y with time-varying matrices; a is reached by u and
// z but seen by nothing; b is seen by y and drives z but nothing reaches it.
LtvModel nonminimal_ltv(RandomEngine& rng, Eigen::MatrixXd* mixing) {
  const Eigen::MatrixXd mix = gaussian(rng, 4, 4) + 2.0 * Eigen::MatrixXd::Identity(4, 4);
  *mixing = mix;
  const Eigen::MatrixXd inv = mix.inverse();
  LtvModel l;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.2 * k;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4), b = Eigen::MatrixXd::Zero(4, 1),
                    c = Eigen::MatrixXd::Zero(1, 4);
    a.topLeftCorner(2, 2) << -1.0 - 0.3 * t, 2.0 + std::sin(t), -2.0, -1.5;
    a.block(2, 0, 1, 2) << 0.4, -0.7 * t;  // z -> a
    a(2, 2) = -3.0;
    a(2, 3) = 0.6;                         // b -> a
    a.block(0, 3, 2, 1) << 0.5, -0.2 * t;  // b -> z
    a(3, 3) = -0.5;
    b << 1.0, 0.5 + 0.1 * t, 1.2, 0.0;
    c << 0.3, 1.0 - 0.2 * t, 0.0, 0.8;
    l.time_s.push_back(t);
    l.models.push_back(named(mix * a * inv, mix * b, c * inv, Eigen::MatrixXd::Zero(1, 1)));
  }
  return l;
}

TEST(BalancedReduction, NonminimalLtvModelIsReducedExactlyByAConstantProjection) {
  RandomEngine rng = make_engine(31, 0, RandomStream::kSampling);
  Eigen::MatrixXd mix;
  const LtvModel full = nonminimal_ltv(rng, &mix);
  const iqc::LtvSystem sys = to_ltv_system(full);
  const double t0 = 0.0, tf = 2.0;
  const GainEnvelope ge = gain_envelope(sys, {0}, {0}, t0, tf, 1e-9);
  ASSERT_TRUE(ge.ok) << ge.reason;
  const ObservabilityIntegral oi =
      observability_integral(sys, {0}, {1.0}, {0}, {1.0}, t0, tf, 1e-9);
  ASSERT_TRUE(oi.ok) << oi.reason;
  const BalancedCoordinates bc = balanced_coordinates(ge.gramian_integral, oi.gramian_integral, 2);
  ASSERT_EQ(bc.kept, 2);
  // Two states the input-output map needs, two it does not.
  EXPECT_LT(bc.singular_values(2), 1e-5 * bc.singular_values(1));

  LinearSimulationOptions so;
  so.rel_tol = 1e-10;
  so.abs_tol = 1e-13;
  std::vector<double> times;
  for (int k = 0; k <= 200; ++k) times.push_back(0.01 * k);
  const auto input = [](double t) { return Eigen::VectorXd::Constant(1, std::sin(3.0 * t) + 0.5); };
  const LinearResponse yf = simulate_linear(sys, input, times, so);
  ASSERT_TRUE(yf.ok) << yf.reason;
  const double peak = yf.outputs.cwiseAbs().maxCoeff();
  ASSERT_GT(peak, 0.1);
  for (BalancedElimination how :
       {BalancedElimination::kTruncate, BalancedElimination::kResidualise}) {
    const LtvModel red = reduce_in_balanced_coordinates(full, all_states(4), bc, how);
    ASSERT_EQ(red.models.front().nx(), 2);
    EXPECT_EQ(red.models.front().state_names.front(), "balanced.z01");
    const LinearResponse yr = simulate_linear(to_ltv_system(red), input, times, so);
    ASSERT_TRUE(yr.ok) << yr.reason;
    EXPECT_LT((yf.outputs - yr.outputs).cwiseAbs().maxCoeff(), kExactResponseTol * peak);
  }
}

}  // namespace
}  // namespace hale::linearize
