#pragma once
// The simulator's integrator: common/ode_solver.hpp with the simulator's choices. Adams (the
// default) iterates without a Jacobian, BDF with a dense Newton solve, and the explicit
// Runge-Kutta needs neither; per-state absolute tolerances; statistics summed over restarts.
//
// Why the one-step method exists: the flight-control computer changes its commands at every
// sample, which is a discontinuity of the right-hand side. A multistep method must restart at
// order 1 with small steps after each one (measured on the closed-loop takeoff: about 14 steps
// per 20 ms sample), while a Runge-Kutta step needs no history and restarts at full order.
#include <Eigen/Core>

#include <string>

#include "common/ode_solver.hpp"

namespace hale::sim {

using IntegrationMethod = OdeMethod;

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::kAdams;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  // Per-state absolute tolerances are absolute_tolerance * absolute_tolerance_scales(i) when this
  // is non-empty (one entry per state): states of very different size (metres of position,
  // centimetres of modal amplitude, milliradians of attitude) each get an error bound that means
  // the same thing. Empty: the scalar for every state.
  Eigen::VectorXd absolute_tolerance_scales;
  long max_steps_per_call = 20000;
  double max_step_s = 0.0;  // 0: no limit
  int max_order = 0;        // 0: CVODE default (12 Adams, 5 BDF)
  bool warm_start = true;   // after a restart, begin with the last step size of the segment before
};

struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long linear_setups = 0;
  long jacobian_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_failures = 0;
  long reinitialisations = 0;
};

// Right-hand side: xdot = f(t, x). Return 0 on success, > 0 for a recoverable failure (CVODE
// retries with a smaller step), < 0 to stop. An exception stops the solver and leaves advance().
using RightHandSide = OdeRightHandSide;

class CvodeIntegrator {
 public:
  CvodeIntegrator(int n_states, RightHandSide rhs, const IntegratorOptions& options);

  // Restarts the integration at (t0, x0): the first call and after every discontinuity.
  void reinitialise(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0);

  // Integrates to exactly t_stop (never past it). Returns an empty string on success, otherwise
  // the solver's reason; `x` holds the state at the time reached, `t_reached` that time.
  std::string advance(double t_stop, Eigen::VectorXd& x, double& t_reached);

  [[nodiscard]] IntegratorStats stats() const;
  [[nodiscard]] int size() const { return solver_.size(); }

 private:
  OdeSolver solver_;
  IntegratorStats accumulated_;  // of the segments before the last restart
};

}  // namespace hale::sim
