// common/ode_solver: every method and iteration against analytic solutions, roots, and the
// discipline of the wrapper: an exception thrown in a callback reaches the caller (after the solver
// has returned, so nothing leaks: run under the sanitizer build), a failed setup call throws
// naming the call, and a failed integration is a reported result.
#include "common/ode_solver.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hale {
namespace {

constexpr double kDecayRate = 2.0;  // y' = -k y
constexpr double kOmega = 3.0;      // x'' = -w^2 x

OdeSolverOptions tight(OdeMethod method, OdeIteration iteration) {
  OdeSolverOptions o;
  o.method = method;
  o.iteration = iteration;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-12;
  o.max_steps_per_call = 100000;
  o.print_solver_messages = false;  // the failures below are on purpose
  return o;
}

OdeFunctions decay() {
  OdeFunctions f;
  f.rhs = [](double, const ConstOdeVector& y, OdeVector ydot) {
    ydot = -kDecayRate * y;
    return 0;
  };
  return f;
}

Eigen::VectorXd pair(double a, double b) {
  Eigen::VectorXd v(2);
  v << a, b;
  return v;
}

// y = (x, v): x' = v, v' = -w^2 x; J = [0 1; -w^2 0].
// Dynamic sizes throughout: GCC 12 at -O3 reports false array-bounds errors inside Eigen's
// fixed-size 2x2 kernels.
Eigen::MatrixXd oscillator_jacobian() {
  Eigen::MatrixXd J(2, 2);
  J << 0.0, 1.0, -kOmega * kOmega, 0.0;
  return J;
}

OdeFunctions oscillator() {
  OdeFunctions f;
  f.rhs = [](double, const ConstOdeVector& y, OdeVector ydot) {
    ydot = oscillator_jacobian() * y;
    return 0;
  };
  return f;
}

// The exact solve of (I - gamma J) z = r for the oscillator: the preconditioner of the Newton
// iterations that need one.
void add_exact_preconditioner(OdeFunctions& f) {
  f.preconditioner_setup = [](double, const ConstOdeVector&, bool, bool& updated, double) {
    updated = true;
    return 0;
  };
  f.preconditioner_solve = [](const ConstOdeVector& r, OdeVector z, double gamma) {
    const Eigen::MatrixXd newton = Eigen::MatrixXd::Identity(2, 2) - gamma * oscillator_jacobian();
    z = newton.partialPivLu().solve(r);
    return 0;
  };
}

Eigen::VectorXd oscillator_exact(double t) {
  return pair(std::cos(kOmega * t), -kOmega * std::sin(kOmega * t));
}

struct Case {
  OdeMethod method;
  OdeIteration iteration;
};

class EveryMethod : public ::testing::TestWithParam<Case> {};

TEST_P(EveryMethod, ExponentialDecayMatchesTheAnalyticSolution) {
  const Eigen::VectorXd y0 = Eigen::VectorXd::Constant(3, 1.5);
  OdeFunctions f = decay();
  if (GetParam().iteration == OdeIteration::kNewtonDense) {
    f.jacobian = [](double, const ConstOdeVector&, Eigen::Ref<Eigen::MatrixXd> J) {
      J = -kDecayRate * Eigen::MatrixXd::Identity(J.rows(), J.cols());
      return 0;
    };
  }
  if (GetParam().iteration == OdeIteration::kNewtonPreconditioner ||
      GetParam().iteration == OdeIteration::kNewtonGmres) {
    f.preconditioner_solve = [](const ConstOdeVector& r, OdeVector z, double gamma) {
      z = r / (1.0 + gamma * kDecayRate);
      return 0;
    };
  }
  OdeSolver solver(f, 0.0, y0, tight(GetParam().method, GetParam().iteration));
  for (const double t_out : {0.25, 1.0, 2.5}) {
    const OdeAdvance reached = solver.advance(t_out);
    ASSERT_TRUE(reached.ok()) << reached.failure;
    // CVODE may step past t_out and interpolate; the value is at t_out either way.
    const double exact = 1.5 * std::exp(-kDecayRate * t_out);
    for (Eigen::Index i = 0; i < 3; ++i) EXPECT_NEAR(solver.state()(i), exact, 1e-7 * 1.5);
  }
  const OdeSolverStats stats = solver.stats();
  EXPECT_GT(stats.steps, 10);
  EXPECT_GE(stats.rhs_evaluations, stats.steps);
}

TEST_P(EveryMethod, HarmonicOscillatorMatchesTheAnalyticSolution) {
  OdeFunctions f = oscillator();
  if (GetParam().iteration != OdeIteration::kNewtonDense) add_exact_preconditioner(f);
  if (GetParam().iteration == OdeIteration::kNewtonGmres) {
    f.jacobian_times = [](const ConstOdeVector& v, OdeVector jv) {
      jv = oscillator_jacobian() * v;
      return 0;
    };
  }
  OdeSolver solver(f, 0.0, oscillator_exact(0.0), tight(GetParam().method, GetParam().iteration));
  solver.set_stop_time(4.0);
  for (const double t_out : {0.5, 1.7, 4.0}) {
    const OdeAdvance reached = solver.advance(t_out);
    ASSERT_TRUE(reached.ok()) << reached.failure;
    EXPECT_DOUBLE_EQ(reached.t, t_out);
    // A few periods at rtol 1e-10: the global error stays well below 1e-6 of the amplitude.
    EXPECT_NEAR((solver.state() - oscillator_exact(t_out)).norm(), 0.0, 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(
    OdeSolver, EveryMethod,
    ::testing::Values(Case{OdeMethod::kBdf, OdeIteration::kNewtonDense},
                      Case{OdeMethod::kBdf, OdeIteration::kNewtonGmres},
                      Case{OdeMethod::kBdf, OdeIteration::kNewtonPreconditioner},
                      Case{OdeMethod::kAdams, OdeIteration::kFixedPoint},
                      Case{OdeMethod::kAdams, OdeIteration::kNewtonDense},
                      Case{OdeMethod::kRungeKutta, OdeIteration::kFixedPoint}));

TEST(OdeSolver, StopsAtARootOfTheRootFunction) {
  for (const OdeMethod method : {OdeMethod::kBdf, OdeMethod::kRungeKutta}) {
    OdeFunctions f = decay();
    f.root_count = 1;
    f.roots = [](double, const ConstOdeVector& y, OdeVector g) {
      g(0) = y(0) - 0.5;
      return 0;
    };
    OdeSolver solver(f, 0.0, Eigen::VectorXd::Ones(1), tight(method, OdeIteration::kNewtonDense));
    const OdeAdvance reached = solver.advance(5.0);
    ASSERT_TRUE(reached.ok()) << reached.failure;
    EXPECT_TRUE(reached.root_found);
    EXPECT_NEAR(reached.t, std::log(2.0) / kDecayRate, 1e-8);
    EXPECT_EQ(solver.roots_found(), std::vector<int>{-1});  // g decreasing through zero
  }
}

TEST(OdeSolver, ReinitialiseRestartsFromTheNewState) {
  OdeSolverOptions o = tight(OdeMethod::kAdams, OdeIteration::kFixedPoint);
  o.warm_start = true;
  OdeSolver solver(decay(), 0.0, Eigen::VectorXd::Ones(1), o);
  ASSERT_TRUE(solver.advance(1.0).ok());
  solver.reinitialise(1.0, Eigen::VectorXd::Constant(1, 4.0));
  const OdeAdvance reached = solver.advance(2.0);
  ASSERT_TRUE(reached.ok()) << reached.failure;
  EXPECT_NEAR(solver.state()(0), 4.0 * std::exp(-kDecayRate), 1e-8);
}

TEST(OdeSolver, RecoverableRightHandSideFailureIsRetriedWithASmallerStep) {
  OdeFunctions f = decay();
  int failures = 0;
  f.rhs = [&failures](double t, const ConstOdeVector& y, OdeVector ydot) {
    if (t > 0.5 && failures < 3) {
      ++failures;
      return 1;
    }
    ydot = -kDecayRate * y;
    return 0;
  };
  OdeSolver solver(f, 0.0, Eigen::VectorXd::Ones(1),
                   tight(OdeMethod::kBdf, OdeIteration::kNewtonDense));
  const OdeAdvance reached = solver.advance(1.0);
  ASSERT_TRUE(reached.ok()) << reached.failure;
  EXPECT_EQ(failures, 3);
  EXPECT_NEAR(solver.state()(0), std::exp(-kDecayRate), 1e-8);
}

// An exception from each kind of callback leaves advance() with its own message, and the solver
// can be restarted afterwards.
void expect_rethrown(OdeSolver& solver, const std::string& message) {
  try {
    (void)solver.advance(1.0);
    ADD_FAILURE() << "no exception, expected '" << message << "'";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(OdeSolver, ExceptionFromTheRightHandSideReachesTheCaller) {
  for (const OdeMethod method : {OdeMethod::kBdf, OdeMethod::kAdams, OdeMethod::kRungeKutta}) {
    OdeFunctions f = decay();
    bool armed = true;
    int throws = 0;
    f.rhs = [&armed, &throws](double t, const ConstOdeVector& y, OdeVector ydot) {
      if (armed && t > 0.25) {
        ++throws;
        throw std::runtime_error("rhs: no aerodynamic data here");
      }
      ydot = -kDecayRate * y;
      return 0;
    };
    const OdeIteration iteration =
        method == OdeMethod::kBdf ? OdeIteration::kNewtonDense : OdeIteration::kFixedPoint;
    OdeSolver solver(f, 0.0, Eigen::VectorXd::Ones(2), tight(method, iteration));
    expect_rethrown(solver, "rhs: no aerodynamic data here");
    EXPECT_EQ(throws, 1);  // no user code runs after the exception
    armed = false;
    solver.reinitialise(0.0, Eigen::VectorXd::Ones(2));
    ASSERT_TRUE(solver.advance(1.0).ok());
    EXPECT_NEAR(solver.state()(0), std::exp(-kDecayRate), 1e-8);
  }
}

TEST(OdeSolver, ExceptionFromTheJacobianReachesTheCaller) {
  OdeFunctions f = decay();
  f.jacobian = [](double, const ConstOdeVector&, Eigen::Ref<Eigen::MatrixXd>) -> int {
    throw std::runtime_error("jacobian: singular model");
  };
  OdeSolver solver(f, 0.0, Eigen::VectorXd::Ones(2),
                   tight(OdeMethod::kBdf, OdeIteration::kNewtonDense));
  expect_rethrown(solver, "jacobian: singular model");
}

TEST(OdeSolver, ExceptionFromThePreconditionerReachesTheCaller) {
  for (const OdeIteration iteration :
       {OdeIteration::kNewtonGmres, OdeIteration::kNewtonPreconditioner}) {
    OdeFunctions f = oscillator();
    add_exact_preconditioner(f);
    f.preconditioner_solve = [](const ConstOdeVector&, OdeVector, double) -> int {
      throw std::runtime_error("preconditioner: factorisation lost");
    };
    OdeSolver solver(f, 0.0, oscillator_exact(0.0), tight(OdeMethod::kBdf, iteration));
    expect_rethrown(solver, "preconditioner: factorisation lost");
  }
}

TEST(OdeSolver, ExceptionFromARootFunctionReachesTheCaller) {
  OdeFunctions f = decay();
  f.root_count = 2;
  f.roots = [](double t, const ConstOdeVector&, OdeVector g) {
    if (t > 0.1) throw std::runtime_error("roots: guard evaluation failed");
    g.setOnes();
    return 0;
  };
  OdeSolver solver(f, 0.0, Eigen::VectorXd::Ones(1),
                   tight(OdeMethod::kBdf, OdeIteration::kNewtonDense));
  expect_rethrown(solver, "roots: guard evaluation failed");
}

std::string setup_error(const OdeSolverOptions& options, Eigen::Index n = 2) {
  try {
    OdeSolver solver(decay(), 0.0, Eigen::VectorXd::Ones(n), options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no exception";
}

TEST(OdeSolver, FailedSetupThrowsNamingTheCallAndTheReason) {
  OdeSolverOptions o = tight(OdeMethod::kBdf, OdeIteration::kNewtonDense);
  o.relative_tolerance = -1e-6;
  EXPECT_EQ(setup_error(o),
            "SUNDIALS: CVodeSStolerances failed with flag -22 (reltol < 0 illegal.)");

  // A per-state tolerance vector is made before the call that rejects it: it must not leak.
  o.relative_tolerance = 1e-6;
  o.absolute_tolerances = pair(1e-8, -1e-8);
  EXPECT_EQ(setup_error(o),
            "SUNDIALS: CVodeSVtolerances failed with flag -22 (abstol has negative component(s) "
            "(illegal).)");

  o.absolute_tolerances.resize(0);
  o.max_order = 9;  // BDF's highest order is 5
  EXPECT_NE(setup_error(o).find("SUNDIALS: CVodeSetMaxOrd failed with flag -22"), std::string::npos)
      << setup_error(o);

  OdeSolverOptions rk = tight(OdeMethod::kRungeKutta, OdeIteration::kFixedPoint);
  rk.absolute_tolerances = pair(1e-8, -1e-8);
  EXPECT_NE(setup_error(rk).find("SUNDIALS: ERKStepSVtolerances failed with flag"),
            std::string::npos)
      << setup_error(rk);
}

TEST(OdeSolver, FailedIntegrationIsAReportedResult) {
  OdeSolverOptions o = tight(OdeMethod::kBdf, OdeIteration::kNewtonDense);
  o.max_steps_per_call = 5;
  OdeSolver solver(oscillator(), 0.0, oscillator_exact(0.0), o);
  const OdeAdvance reached = solver.advance(10.0);
  EXPECT_FALSE(reached.ok());
  EXPECT_EQ(reached.failure, "CVODE: CV_TOO_MUCH_WORK");
  EXPECT_GT(reached.t, 0.0);
  EXPECT_LT(reached.t, 10.0);

  OdeFunctions f = decay();
  f.rhs = [](double, const ConstOdeVector&, OdeVector) { return -1; };
  OdeSolver stopped(f, 0.0, Eigen::VectorXd::Ones(1), o);
  EXPECT_EQ(stopped.advance(1.0).failure, "CVODE: CV_RHSFUNC_FAIL");
}

TEST(OdeSolver, CustomisedVectorIsUsedForTheWorkVectors) {
  // The hook sees the state vector before the solver clones its work vectors from it.
  int calls = 0;
  OdeSolverOptions o = tight(OdeMethod::kBdf, OdeIteration::kNewtonDense);
  o.customise_vector = [&calls](N_Vector v) {
    ++calls;
    EXPECT_EQ(N_VGetLength(v), 3);
  };
  OdeSolver solver(decay(), 0.0, Eigen::VectorXd::Ones(3), o);
  EXPECT_EQ(calls, 1);
  ASSERT_TRUE(solver.advance(1.0).ok());
}

}  // namespace
}  // namespace hale
