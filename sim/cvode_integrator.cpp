#include "sim/cvode_integrator.hpp"

#include <utility>

#include "common/error.hpp"
#include "common/serial_nvector_ops.hpp"

namespace hale::sim {
namespace {

OdeSolverOptions solver_options(int n_states, const IntegratorOptions& options) {
  OdeSolverOptions s;
  s.method = options.method;
  // Adams: functional iteration needs no Jacobian (cheap restarts at every FCS sample).
  s.iteration = options.method == IntegrationMethod::kBdf ? OdeIteration::kNewtonDense
                                                          : OdeIteration::kFixedPoint;
  s.relative_tolerance = options.relative_tolerance;
  s.absolute_tolerance = options.absolute_tolerance;
  if (options.absolute_tolerance_scales.size() != 0) {
    HALE_DEMAND(options.absolute_tolerance_scales.size() == n_states,
                "one tolerance scale per state");
    s.absolute_tolerances = options.absolute_tolerance * options.absolute_tolerance_scales;
  }
  s.max_steps_per_call = options.max_steps_per_call;
  s.max_step = options.max_step_s;
  s.max_order = options.max_order;
  s.warm_start = options.warm_start;
  s.customise_vector = use_compiled_serial_ops;  // the same bits, faster
  return s;
}

OdeFunctions right_hand_side(RightHandSide rhs) {
  OdeFunctions f;
  f.rhs = std::move(rhs);
  return f;
}

// The state before the first reinitialise().
Eigen::VectorXd zero_state(int n_states) {
  HALE_DEMAND(n_states > 0, "integrator needs at least one state");
  return Eigen::VectorXd::Zero(n_states);
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(int n_states, RightHandSide rhs, const IntegratorOptions& options)
    : solver_(right_hand_side(std::move(rhs)), 0.0, zero_state(n_states),
              solver_options(n_states, options)) {}

void CvodeIntegrator::reinitialise(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) {
  // A restart resets the solver's counters: keep the totals of the finished segments.
  accumulated_ = stats();
  ++accumulated_.reinitialisations;
  solver_.reinitialise(t0, x0);
}

std::string CvodeIntegrator::advance(double t_stop, Eigen::VectorXd& x, double& t_reached) {
  solver_.set_stop_time(t_stop);
  OdeAdvance reached = solver_.advance(t_stop);
  x = solver_.state();
  t_reached = reached.t;
  return std::move(reached.failure);
}

IntegratorStats CvodeIntegrator::stats() const {
  const OdeSolverStats s = solver_.stats();
  IntegratorStats total = accumulated_;
  total.steps += s.steps;
  total.rhs_evaluations += s.rhs_evaluations + s.linear_solver_rhs_evaluations;
  total.linear_setups += s.linear_setups;
  total.jacobian_evaluations += s.jacobian_evaluations;
  total.error_test_failures += s.error_test_failures;
  total.nonlinear_iterations += s.nonlinear_iterations;
  total.nonlinear_failures += s.nonlinear_failures;
  return total;
}

}  // namespace hale::sim
