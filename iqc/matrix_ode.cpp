#include "iqc/matrix_ode.hpp"

#include <utility>

#include "common/ode_solver.hpp"
#include "iqc/fast_nvector.hpp"
#include "iqc/lyapunov.hpp"

namespace hale::iqc {
namespace {

struct Workspace {
  MatrixOde* ode = nullptr;
  Eigen::Index n = 0;
  Eigen::MatrixXd P, F, K, E, C;
  LyapunovSolver lyap;
  Eigen::MatrixXd K_jt;  // Jacobian factor for the Jacobian-vector products
  std::string failure;
  double failure_t = 0.0;
  long prec_solves = 0;
  long jac_products = 0;
  bool symmetric = false;  // state kept exactly symmetric (modified Newton solver)
};

// The solver's vector of n^2 entries as the n x n matrix it holds (column-major).
Eigen::Map<const Eigen::MatrixXd> as_matrix(const ConstOdeVector& v, Eigen::Index n) {
  return {v.data(), n, n};
}
Eigen::Map<Eigen::MatrixXd> as_matrix(OdeVector& v, Eigen::Index n) { return {v.data(), n, n}; }
Eigen::Map<const Eigen::MatrixXd> state_matrix(const OdeSolver& solver, Eigen::Index n) {
  return {solver.state().data(), n, n};
}

int rhs(Workspace& w, double t, const ConstOdeVector& y, OdeVector ydot) {
  w.P = as_matrix(y, w.n);
  std::string why = w.ode->rhs(t, w.P, w.F);
  if (!why.empty() || !w.F.allFinite()) {
    if (w.failure.empty()) {
      w.failure = why.empty() ? "non-finite derivative" : why;
      w.failure_t = t;
    }
    return -1;
  }
  if (w.symmetric) {
    // The exact right-hand side of a symmetric equation is symmetric; products such as C'MC
    // and U'R^-1U are not, to the last bit.
    as_matrix(ydot, w.n) = 0.5 * (w.F + w.F.transpose());
  } else {
    as_matrix(ydot, w.n) = w.F;
  }
  return 0;
}

int jacobian_times_setup(Workspace& w, double t, const ConstOdeVector& y) {
  w.P = as_matrix(y, w.n);
  return w.ode->jacobian(t, w.P, w.K_jt).empty() ? 0 : 1;
}

int jacobian_times(Workspace& w, const ConstOdeVector& v, OdeVector jv) {
  const auto V = as_matrix(v, w.n);
  // Krylov vectors are not exactly symmetric, so the general operator V K + K' V is applied.
  w.E.noalias() = V * w.K_jt;
  w.E.noalias() += w.K_jt.transpose() * V;
  as_matrix(jv, w.n) = w.E;
  ++w.jac_products;
  return 0;
}

int preconditioner_setup(Workspace& w, double t, const ConstOdeVector& y, bool jacobian_ok,
                         bool& jacobian_updated) {
  if (jacobian_ok) {
    jacobian_updated = false;
    return 0;
  }
  w.P = as_matrix(y, w.n);
  if (!w.ode->jacobian(t, w.P, w.K).empty()) return 1;
  if (!w.lyap.factor(w.K)) return 1;
  jacobian_updated = true;
  return 0;
}

int preconditioner_solve(Workspace& w, const ConstOdeVector& r, OdeVector z, double gamma) {
  // (I - gamma J) Z = R with J[Z] = K'Z + ZK  <=>  (K - I/(2 gamma))' Z + Z (K - I/(2 gamma))
  // = -R / gamma.
  const auto R = as_matrix(r, w.n);
  w.C = -R / gamma;
  ++w.prec_solves;
  // The modified Newton iteration keeps every vector exactly symmetric (rhs symmetrises F), so
  // its solves use the symmetric variant; GMRES needs the general one.
  const bool ok = w.symmetric ? w.lyap.solve_symmetric(-1.0 / (2.0 * gamma), w.C, w.E)
                              : w.lyap.solve(-1.0 / (2.0 * gamma), w.C, w.E);
  if (!ok) return 1;
  as_matrix(z, w.n) = w.E;
  return 0;
}

// The Newton-Lyapunov solver is the modified Newton iteration whose preconditioner is the exact
// Newton matrix I - gamma J(K) for the Jacobian factor K of the last setup, solved by
// Bartels-Stewart (the shift gamma is applied in the solve, so a change of gamma needs no
// refactorisation). GMRES around the same preconditioner needs an extra preconditioner solve, a
// Jacobian product and the orthogonalisation per linear solve. The dense solver differentiates
// by difference quotients.
OdeFunctions matrix_ode_functions(Workspace& w, LinearSolverKind kind) {
  OdeFunctions f;
  f.rhs = [&w](double t, const ConstOdeVector& y, OdeVector ydot) { return rhs(w, t, y, ydot); };
  if (kind == LinearSolverKind::kDense) return f;
  f.preconditioner_setup = [&w](double t, const ConstOdeVector& y, bool jacobian_ok,
                                bool& jacobian_updated, double /*gamma*/) {
    return preconditioner_setup(w, t, y, jacobian_ok, jacobian_updated);
  };
  f.preconditioner_solve = [&w](const ConstOdeVector& r, OdeVector z, double gamma) {
    return preconditioner_solve(w, r, z, gamma);
  };
  if (kind == LinearSolverKind::kKrylovLyapunov) {
    f.jacobian_times_setup = [&w](double t, const ConstOdeVector& y) {
      return jacobian_times_setup(w, t, y);
    };
    f.jacobian_times = [&w](const ConstOdeVector& v, OdeVector jv) {
      return jacobian_times(w, v, jv);
    };
  }
  return f;
}

OdeSolverOptions solver_options(const MatrixOdeOptions& options) {
  OdeSolverOptions s;
  s.method = OdeMethod::kBdf;
  s.iteration = options.linear_solver == LinearSolverKind::kNewtonLyapunov
                    ? OdeIteration::kNewtonPreconditioner
                : options.linear_solver == LinearSolverKind::kKrylovLyapunov
                    ? OdeIteration::kNewtonGmres
                    : OdeIteration::kNewtonDense;
  s.relative_tolerance = options.rel_tol;
  s.absolute_tolerance = options.abs_tol;
  if (options.abs_tol_matrix.size() > 0) {
    s.absolute_tolerances = options.abs_tol_matrix.reshaped();
  }
  s.max_steps_per_call = options.max_steps;
  s.max_order = options.max_order;
  s.print_solver_messages = false;           // every failure is reported in the result
  s.customise_vector = use_fast_serial_ops;  // the work vectors are cloned from the state
  return s;
}

}  // namespace

MatrixOdeResult integrate_matrix_ode(MatrixOde& ode, double t_start, double t_end,
                                     Eigen::MatrixXd& P, const MatrixOdeOptions& options,
                                     const StepObserver& observer) {
  MatrixOdeResult result;
  result.t = t_start;
  if (t_start == t_end) return result;
  Workspace w;
  w.ode = &ode;
  w.n = P.rows();
  w.symmetric = options.linear_solver == LinearSolverKind::kNewtonLyapunov;
  const Eigen::MatrixXd P0 = w.symmetric ? Eigen::MatrixXd(0.5 * (P + P.transpose())) : P;
  OdeSolver solver(matrix_ode_functions(w, options.linear_solver), t_start,
                   Eigen::Map<const Eigen::VectorXd>(P0.data(), P0.size()),
                   solver_options(options));
  solver.set_stop_time(t_end);

  double t = t_start;
  const double direction = t_end > t_start ? 1.0 : -1.0;
  // CVODE's own step limit counts the steps of one call, and each call here takes one step: the
  // limit on the whole integration is counted here, so every integration ends with a reason.
  long steps_taken = 0;
  while (direction * (t_end - t) > 0.0) {
    if (++steps_taken > options.max_steps) {
      result.outcome = MatrixOdeOutcome::kStepLimit;
      result.reason = "step limit of " + std::to_string(options.max_steps) +
                      " steps (riccati.max_steps) reached before t = " + std::to_string(t_end);
      result.t = t;
      break;
    }
    OdeAdvance reached = solver.step(t_end);
    t = reached.t;
    if (!reached.ok()) {
      result.t = t;
      if (!w.failure.empty()) {
        result.outcome = MatrixOdeOutcome::kRhsFailed;
        result.reason = w.failure;
        result.t = w.failure_t;
      } else {
        result.outcome = MatrixOdeOutcome::kSolverFailed;
        result.reason = std::move(reached.failure);
      }
      break;
    }
    w.P = state_matrix(solver, w.n);
    if (observer && !observer(t, w.P)) {
      result.outcome = MatrixOdeOutcome::kStoppedByObserver;
      result.t = t;
      break;
    }
    result.t = t;
  }
  P = state_matrix(solver, w.n);

  const OdeSolverStats stats = solver.stats();
  result.stats.steps = stats.steps;
  result.stats.rhs_evals = stats.rhs_evaluations;
  result.stats.lin_iters = stats.linear_iterations;
  result.stats.prec_setups = stats.preconditioner_setups;
  result.stats.prec_solves = w.prec_solves;
  result.stats.jac_products = w.jac_products;
  return result;
}

}  // namespace hale::iqc
