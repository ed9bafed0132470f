// sim::CvodeIntegrator, the simulator's adapter over common/ode_solver: each method on a harmonic
// oscillator restarted at every "sample" (as the FCS loop does), statistics summed over the
// restarts, a callback's exception and a solver failure as the caller sees them.
#include "sim/cvode_integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hale::sim {
namespace {

constexpr double kOmega = 2.0;

// Dynamic sizes: GCC 12 at -O3 reports false array-bounds errors inside Eigen's fixed-size kernels.
Eigen::VectorXd pair(double a, double b) {
  Eigen::VectorXd v(2);
  v << a, b;
  return v;
}

RightHandSide oscillator() {
  return [](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot(0) = x(1);
    xdot(1) = -kOmega * kOmega * x(0);
    return 0;
  };
}

class EachMethod : public ::testing::TestWithParam<IntegrationMethod> {};

TEST_P(EachMethod, OscillatorRestartedAtEverySampleMatchesTheAnalyticSolution) {
  IntegratorOptions options;
  options.method = GetParam();
  options.relative_tolerance = 1e-10;
  options.absolute_tolerance = 1e-10;
  options.absolute_tolerance_scales = pair(1.0, kOmega);  // x and v = x' sizes
  CvodeIntegrator integrator(2, oscillator(), options);
  Eigen::VectorXd x = pair(1.0, 0.0);
  constexpr int kSamples = 50;
  constexpr double kSampleS = 0.04;
  long steps_before = 0;
  for (int k = 0; k < kSamples; ++k) {
    integrator.reinitialise(k * kSampleS, x);
    double reached = 0.0;
    ASSERT_EQ(integrator.advance((k + 1) * kSampleS, x, reached), "");
    EXPECT_DOUBLE_EQ(reached, (k + 1) * kSampleS);  // exactly at the stop time, never past it
    EXPECT_GT(integrator.stats().steps, steps_before);
    steps_before = integrator.stats().steps;
  }
  const double t = kSamples * kSampleS;
  EXPECT_NEAR(x(0), std::cos(kOmega * t), 1e-7);
  EXPECT_NEAR(x(1), -kOmega * std::sin(kOmega * t), 1e-7);
  const IntegratorStats stats = integrator.stats();
  EXPECT_EQ(stats.reinitialisations, kSamples);
  EXPECT_GE(stats.rhs_evaluations, stats.steps);
  if (GetParam() == IntegrationMethod::kBdf) {
    EXPECT_GT(stats.jacobian_evaluations, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(CvodeIntegrator, EachMethod,
                         ::testing::Values(IntegrationMethod::kAdams, IntegrationMethod::kBdf,
                                           IntegrationMethod::kRungeKutta));

TEST(CvodeIntegrator, ExceptionFromTheRightHandSideLeavesAdvance) {
  for (const auto method :
       {IntegrationMethod::kAdams, IntegrationMethod::kBdf, IntegrationMethod::kRungeKutta}) {
    IntegratorOptions options;
    options.method = method;
    CvodeIntegrator integrator(
        2,
        [](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
          if (t > 0.5) throw std::invalid_argument("state outside the aerodynamic tables");
          xdot = -x;
          return 0;
        },
        options);
    integrator.reinitialise(0.0, pair(1.0, 2.0));
    Eigen::VectorXd x;
    double reached = 0.0;
    EXPECT_THROW(
        {
          try {
            (void)integrator.advance(1.0, x, reached);
          } catch (const std::invalid_argument& e) {
            EXPECT_STREQ(e.what(), "state outside the aerodynamic tables");
            throw;
          }
        },
        std::invalid_argument);
  }
}

TEST(CvodeIntegrator, SolverFailureIsTheReasonReturned) {
  IntegratorOptions options;
  options.max_steps_per_call = 3;
  options.relative_tolerance = 1e-10;
  options.method = IntegrationMethod::kBdf;
  CvodeIntegrator bdf(2, oscillator(), options);
  bdf.reinitialise(0.0, pair(1.0, 0.0));
  Eigen::VectorXd x;
  double reached = 0.0;
  EXPECT_EQ(bdf.advance(10.0, x, reached), "CVODE: CV_TOO_MUCH_WORK");
  EXPECT_GT(reached, 0.0);
  EXPECT_LT(reached, 10.0);
  ASSERT_EQ(x.size(), 2);  // the state at the time reached

  options.method = IntegrationMethod::kRungeKutta;
  CvodeIntegrator rk(2, oscillator(), options);
  rk.reinitialise(0.0, pair(1.0, 0.0));
  EXPECT_EQ(rk.advance(10.0, x, reached), "ARKODE: ARK_TOO_MUCH_WORK");
}

}  // namespace
}  // namespace hale::sim
