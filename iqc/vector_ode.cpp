#include "iqc/vector_ode.hpp"

#include <string>
#include <utility>

#include "common/ode_solver.hpp"

namespace hale::iqc {
namespace {

struct Data {
  const VectorOdeFunctions* f = nullptr;
  Eigen::VectorXd x, xdot;
  Eigen::MatrixXd J;
};

OdeFunctions dense_functions(Data& d) {
  OdeFunctions out;
  out.rhs = [&d](double t, const ConstOdeVector& y, OdeVector ydot) {
    d.x = y;
    d.f->rhs(t, d.x, d.xdot);
    if (!d.xdot.allFinite()) return -1;
    ydot = d.xdot;
    return 0;
  };
  out.jacobian = [&d](double t, const ConstOdeVector& y, Eigen::Ref<Eigen::MatrixXd> J) {
    d.x = y;
    d.f->jacobian(t, d.x, d.J);
    J = d.J;
    return 0;
  };
  return out;
}

}  // namespace

VectorOdeResult integrate_vector_ode(const VectorOdeFunctions& f, const Eigen::VectorXd& x0,
                                     const std::vector<double>& times, double rel_tol,
                                     double abs_tol) {
  VectorOdeResult out;
  out.states.push_back(x0);
  if (times.size() < 2) return out;
  Data d;
  d.f = &f;
  // One budget for the whole integration (CVODE's counts the steps of one call, and there is a
  // call per output time): no adjoint or worst-case signal of this engine needs more.
  constexpr long kMaxTotalSteps = 1000000;
  OdeSolverOptions options;
  options.method = OdeMethod::kBdf;
  options.iteration = OdeIteration::kNewtonDense;
  options.relative_tolerance = rel_tol;
  options.absolute_tolerance = abs_tol;
  options.max_steps_per_call = kMaxTotalSteps;
  options.print_solver_messages = false;  // a failure is reported in the result
  OdeSolver solver(dense_functions(d), times.front(), x0, options);
  solver.set_stop_time(times.back());
  double t = times.front();
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] == t) {
      out.states.push_back(out.states.back());
      continue;
    }
    OdeAdvance reached = solver.advance(times[i]);
    t = reached.t;
    if (!reached.ok()) {
      out.ok = false;
      out.reason = std::move(reached.failure);
      break;
    }
    out.states.emplace_back(solver.state());
    if (solver.stats().steps > kMaxTotalSteps && i + 1 < times.size()) {
      out.ok = false;
      out.reason = "CVODE: step budget of " + std::to_string(kMaxTotalSteps) +
                   " steps spent at t = " + std::to_string(t);
      break;
    }
  }
  return out;
}

}  // namespace hale::iqc
