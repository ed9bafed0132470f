// The robust bound on a seeded family of stable LTV systems of 10 to 40 states with lightly damped
// modes (damping 1-3 %), in badly scaled state coordinates (a diagonal similarity spanning four
// decades), each analysed cold at every b:
// - b = 0 is the nominal problem: the bound equals the exact Gramian gain (to the final search
//   tolerance), and b = 0.001 stays within 1e-3 of it;
// - the bound is non-decreasing in b (the uncertainty sets are nested), analysis by analysis,
//   not only after the sweep's repair;
// - it lies above the best sampled static member of the set, with no optimiser warning;
// - it does not depend on the state coordinates (the same system without the scaling).
// With tolerances tied to the size of the multiplier or to the units of the states, an engine
// declares false escapes on such systems and these checks fail.
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "common/random.hpp"
#include "iqc/analysis.hpp"
#include "iqc/gramian.hpp"

namespace hale::iqc {
namespace {

constexpr double kFinalTol = 2e-5;       // twice the final search tolerance (1e-5)
constexpr double kSmallBoundTol = 1e-3;  // b = 0.001 against the nominal gain
constexpr double kMonotoneSlack = 2e-3;  // member resolution between neighbouring b
constexpr double kInvarianceTol = 5e-4;  // same system in other state coordinates
constexpr double kGramianTol = 1e-6;     // its nominal gain, integrated at rtol 1e-7
constexpr double kHorizonS = 3.0;

struct Family {
  LtvSystem scaled;    // badly scaled coordinates
  LtvSystem balanced;  // the same system before the scaling
};

// n states: n/2 lightly damped modes whose frequencies drift by 10 % over the horizon, random
// input and output couplings; the w -> v path is normalised to a peak gain of 1 at t = 0 and the
// e row to a nominal gain of about 1.
Family make_system(int n, std::uint64_t seed) {
  RandomEngine rng = make_engine(seed, static_cast<std::uint64_t>(n), RandomStream::kSampling);
  const int modes = n / 2;
  std::vector<double> omega(modes), zeta(modes);
  for (int i = 0; i < modes; ++i) {
    omega[static_cast<std::size_t>(i)] = 0.5 * std::pow(12.0, uniform01(rng));
    zeta[static_cast<std::size_t>(i)] = 0.01 + 0.02 * uniform01(rng);
  }
  Eigen::MatrixXd B(n, 2), C(2, n);
  for (int i = 0; i < n; ++i) {
    B(i, 0) = standard_normal(rng);
    B(i, 1) = standard_normal(rng);
    C(0, i) = standard_normal(rng);
    C(1, i) = standard_normal(rng);
  }
  Eigen::VectorXd scale(n);
  for (int i = 0; i < n; ++i) scale(i) = std::pow(10.0, -2.0 + 4.0 * uniform01(rng));
  auto A_at = [&](double t) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < modes; ++i) {
      const double w = omega[static_cast<std::size_t>(i)] * (1.0 + 0.1 * t / kHorizonS);
      A(2 * i, 2 * i + 1) = 1.0;
      A(2 * i + 1, 2 * i) = -w * w;
      A(2 * i + 1, 2 * i + 1) = -2.0 * zeta[static_cast<std::size_t>(i)] * w;
    }
    return A;
  };
  // Peak of |Cv (jw - A)^-1 Bw| at t = 0 over a dense grid around the modes.
  double peak = 0.0;
  const Eigen::MatrixXcd A0 = A_at(0.0).cast<std::complex<double>>();
  for (int k = 0; k <= 600; ++k) {
    const double w = 0.2 * std::pow(100.0, k / 600.0);
    const Eigen::MatrixXcd M = std::complex<double>(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - A0;
    const Eigen::VectorXcd x = M.partialPivLu().solve(B.col(0).cast<std::complex<double>>());
    peak = std::max(peak, std::abs((C.row(0).cast<std::complex<double>>() * x)(0)));
  }
  C.row(0) /= peak;
  std::vector<double> times;
  std::vector<StateSpaceSample> plain;
  for (int k = 0; k <= 30; ++k) {
    const double t = kHorizonS * k / 30.0;
    times.push_back(t);
    plain.push_back({A_at(t), B, C, Eigen::MatrixXd::Zero(2, 2)});
  }
  LtvSystem balanced(times, plain);
  const double nominal = nominal_gain_euclidean(balanced, {1, 1, 1, 1}, {0.0, kHorizonS}, {}).gamma;
  for (auto& s : plain) s.C.row(1) /= nominal;
  balanced = LtvSystem(times, plain);
  std::vector<StateSpaceSample> scaled;
  for (const auto& s : plain)
    scaled.push_back({scale.asDiagonal() * s.A * scale.cwiseInverse().asDiagonal(),
                      scale.asDiagonal() * s.B, s.C * scale.cwiseInverse().asDiagonal(), s.D});
  return {LtvSystem(times, scaled), balanced};
}

AnalysisProblem problem(const LtvSystem& plant, double b) {
  AnalysisProblem p;
  p.plant = plant;
  p.nw = 1;
  p.nv = 1;
  p.horizon = {0.0, kHorizonS};
  PdParameterisation pd;
  pd.reference = nominal_gain_euclidean(plant, {1, 1, 1, 1}, p.horizon, {}).gamma;
  p.uncertainty.add(make_dynamic_lti_block(1, 1, b, BasisKind::kAllPass, 1, -1.0, pd));
  p.settings.optimizer.seed = 5;
  p.settings.optimizer.max_evaluations = 120;
  p.settings.optimizer.threads = 2;
  return p;
}

class SeededFamily : public ::testing::TestWithParam<int> {};

TEST_P(SeededFamily, NominalAtZeroMonotoneAboveSamplesAndCoordinateFree) {
  const int n = GetParam();
  const Family sys = make_system(n, 2026);
  const AnalysisResult zero = analyse(problem(sys.scaled, 0.0));
  ASSERT_TRUE(zero.feasible) << zero.reason;
  EXPECT_NEAR(zero.gamma, zero.nominal_gamma, kFinalTol * zero.nominal_gamma);
  EXPECT_GE(zero.gamma, zero.nominal_gamma * (1.0 - 1e-9));

  double previous = zero.gamma;
  for (double b : {0.001, 0.1, 0.3, 0.5}) {
    const AnalysisResult r = analyse(problem(sys.scaled, b));
    ASSERT_TRUE(r.feasible) << "n = " << n << ", b = " << b << ": " << r.reason;
    EXPECT_GE(r.gamma, previous * (1.0 - kMonotoneSlack)) << "n = " << n << ", b = " << b;
    EXPECT_GE(r.gamma, r.sampled_lower * (1.0 - 1e-6)) << "n = " << n << ", b = " << b;
    EXPECT_TRUE(r.warning.empty()) << r.warning;
    if (b == 0.001) {
      EXPECT_LE(r.gamma, r.nominal_gamma * (1.0 + kSmallBoundTol));
    }
    if (b == 0.3) {
      const AnalysisResult other = analyse(problem(sys.balanced, b));
      ASSERT_TRUE(other.feasible) << other.reason;
      EXPECT_NEAR(other.gamma, r.gamma, kInvarianceTol * r.gamma) << "n = " << n;
      EXPECT_NEAR(other.nominal_gamma, r.nominal_gamma, kGramianTol * r.nominal_gamma);
    }
    std::printf(
        "[ measured ] n = %d, b = %.3f: bound %.6f, nominal %.6f, best static %.6f, "
        "%ld solves, %.2f s\n",
        n, b, r.gamma, r.nominal_gamma, r.sampled_lower, r.riccati_solves, r.seconds);
    previous = r.gamma;
  }
}

INSTANTIATE_TEST_SUITE_P(States, SeededFamily, ::testing::Values(10, 24, 40));

}  // namespace
}  // namespace hale::iqc
