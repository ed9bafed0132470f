#include "iqc/matrix_ode.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <memory>

#include "iqc/fast_nvector.hpp"
#include "iqc/lyapunov.hpp"

namespace hale::iqc {
namespace {

// RAII owners of the SUNDIALS handles (one context per integration, as SUNDIALS requires for
// thread safety).
struct Context {
  SUNContext ctx = nullptr;
  Context() { SUNContext_Create(nullptr, &ctx); }
  ~Context() { SUNContext_Free(&ctx); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
};
struct VectorFree {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
struct CvodeFree {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
struct LinSolFree {
  void operator()(_generic_SUNLinearSolver* ls) const { SUNLinSolFree(ls); }
};
struct MatFree {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};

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

Eigen::Map<Eigen::MatrixXd> as_matrix(N_Vector v, Eigen::Index n) {
  return {N_VGetArrayPointer(v), n, n};
}

int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* w = static_cast<Workspace*>(user);
  w->P = as_matrix(y, w->n);
  std::string why = w->ode->rhs(t, w->P, w->F);
  if (!why.empty() || !w->F.allFinite()) {
    if (w->failure.empty()) {
      w->failure = why.empty() ? "non-finite derivative" : why;
      w->failure_t = t;
    }
    return -1;
  }
  if (w->symmetric) {
    // The exact right-hand side of a symmetric equation is symmetric; products such as C'MC
    // and U'R^-1U are not, to the last bit.
    as_matrix(ydot, w->n) = 0.5 * (w->F + w->F.transpose());
  } else {
    as_matrix(ydot, w->n) = w->F;
  }
  return 0;
}

int jtsetup_fn(sunrealtype t, N_Vector y, N_Vector /*fy*/, void* user) {
  auto* w = static_cast<Workspace*>(user);
  w->P = as_matrix(y, w->n);
  return w->ode->jacobian(t, w->P, w->K_jt).empty() ? 0 : 1;
}

int jtimes_fn(N_Vector v, N_Vector Jv, sunrealtype /*t*/, N_Vector /*y*/, N_Vector /*fy*/,
              void* user, N_Vector /*tmp*/) {
  auto* w = static_cast<Workspace*>(user);
  const auto V = as_matrix(v, w->n);
  auto out = as_matrix(Jv, w->n);
  // Krylov vectors are not exactly symmetric, so the general operator V K + K' V is applied.
  w->E.noalias() = V * w->K_jt;
  w->E.noalias() += w->K_jt.transpose() * V;
  out = w->E;
  ++w->jac_products;
  return 0;
}

int psetup_fn(sunrealtype t, N_Vector y, N_Vector /*fy*/, sunbooleantype jok, sunbooleantype* jcur,
              sunrealtype /*gamma*/, void* user) {
  auto* w = static_cast<Workspace*>(user);
  if (jok) {
    *jcur = SUNFALSE;
    return 0;
  }
  w->P = as_matrix(y, w->n);
  if (!w->ode->jacobian(t, w->P, w->K).empty()) return 1;
  if (!w->lyap.factor(w->K)) return 1;
  *jcur = SUNTRUE;
  return 0;
}

int psolve_fn(sunrealtype /*t*/, N_Vector /*y*/, N_Vector /*fy*/, N_Vector r, N_Vector z,
              sunrealtype gamma, sunrealtype /*delta*/, int /*lr*/, void* user) {
  auto* w = static_cast<Workspace*>(user);
  // (I - gamma J) Z = R with J[Z] = K'Z + ZK  <=>  (K - I/(2 gamma))' Z + Z (K - I/(2 gamma))
  // = -R / gamma.
  const auto R = as_matrix(r, w->n);
  w->C = -R / gamma;
  ++w->prec_solves;
  // The modified Newton iteration keeps every vector exactly symmetric (rhs_fn symmetrises F),
  // so its solves use the symmetric variant; GMRES needs the general one.
  const bool ok = w->symmetric ? w->lyap.solve_symmetric(-1.0 / (2.0 * gamma), w->C, w->E)
                               : w->lyap.solve(-1.0 / (2.0 * gamma), w->C, w->E);
  if (!ok) return 1;
  as_matrix(z, w->n) = w->E;
  return 0;
}

void silent_error_handler(int, const char*, const char*, char*, void*) {}

// Modified Newton with the exact Lyapunov solve: a SUNLinearSolver of the iterative type whose
// "iteration" is one application of the preconditioner, which is the exact Newton matrix
// I - gamma J(K) for the Jacobian factor K of the last setup and the current gamma (the shift is
// applied in the Bartels-Stewart solve, so a change of gamma needs no refactorisation and no
// correction). CVODE treats it like a direct solver with a stale Jacobian: when Newton
// converges slowly it asks for a new setup. GMRES around the same preconditioner needs an extra
// preconditioner solve, a Jacobian product and the orthogonalisation per linear solve.
struct NewtonLyapunovContent {
  void* p_data = nullptr;
  SUNPSetupFn p_setup = nullptr;
  SUNPSolveFn p_solve = nullptr;
  int last_flag = 0;
};

NewtonLyapunovContent* content_of(SUNLinearSolver s) {
  return static_cast<NewtonLyapunovContent*>(s->content);
}

SUNLinearSolver_Type nl_gettype(SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; }
SUNLinearSolver_ID nl_getid(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int nl_setatimes(SUNLinearSolver, void*, SUNATimesFn) { return SUNLS_SUCCESS; }
int nl_setpreconditioner(SUNLinearSolver s, void* p_data, SUNPSetupFn setup, SUNPSolveFn solve) {
  content_of(s)->p_data = p_data;
  content_of(s)->p_setup = setup;
  content_of(s)->p_solve = solve;
  return SUNLS_SUCCESS;
}
int nl_setscalingvectors(SUNLinearSolver, N_Vector, N_Vector) { return SUNLS_SUCCESS; }
int nl_setzeroguess(SUNLinearSolver, sunbooleantype) { return SUNLS_SUCCESS; }
int nl_initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
int nl_setup(SUNLinearSolver s, SUNMatrix) {
  auto* c = content_of(s);
  if (c->p_setup == nullptr) return c->last_flag = SUNLS_SUCCESS;
  const int flag = c->p_setup(c->p_data);
  c->last_flag =
      flag == 0 ? SUNLS_SUCCESS : (flag > 0 ? SUNLS_PSET_FAIL_REC : SUNLS_PSET_FAIL_UNREC);
  return c->last_flag;
}
int nl_solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype tol) {
  auto* c = content_of(s);
  if (c->p_solve == nullptr) return c->last_flag = SUNLS_PSOLVE_NULL;
  const int flag = c->p_solve(c->p_data, b, x, tol, SUN_PREC_LEFT);
  c->last_flag =
      flag == 0 ? SUNLS_SUCCESS : (flag > 0 ? SUNLS_PSOLVE_FAIL_REC : SUNLS_PSOLVE_FAIL_UNREC);
  return c->last_flag;
}
int nl_numiters(SUNLinearSolver) { return 1; }
sunrealtype nl_resnorm(SUNLinearSolver) { return 0.0; }
sunindextype nl_lastflag(SUNLinearSolver s) { return content_of(s)->last_flag; }
int nl_space(SUNLinearSolver, long* lenrw, long* leniw) {
  *lenrw = 0;
  *leniw = 0;
  return SUNLS_SUCCESS;
}
int nl_free(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete content_of(s);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

SUNLinearSolver newton_lyapunov_solver(SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) return nullptr;
  s->content = new NewtonLyapunovContent();
  s->ops->gettype = nl_gettype;
  s->ops->getid = nl_getid;
  s->ops->setatimes = nl_setatimes;
  s->ops->setpreconditioner = nl_setpreconditioner;
  s->ops->setscalingvectors = nl_setscalingvectors;
  s->ops->setzeroguess = nl_setzeroguess;
  s->ops->initialize = nl_initialize;
  s->ops->setup = nl_setup;
  s->ops->solve = nl_solve;
  s->ops->numiters = nl_numiters;
  s->ops->resnorm = nl_resnorm;
  s->ops->lastflag = nl_lastflag;
  s->ops->space = nl_space;
  s->ops->free = nl_free;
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
  const auto n2 = static_cast<sunindextype>(w.n * w.n);

  Context ctx;
  std::unique_ptr<_generic_N_Vector, VectorFree> y(N_VNew_Serial(n2, ctx.ctx));
  use_fast_serial_ops(y.get());  // before CVodeInit, which clones its vectors from y
  if (w.symmetric) {
    as_matrix(y.get(), w.n) = 0.5 * (P + P.transpose());
  } else {
    as_matrix(y.get(), w.n) = P;
  }
  std::unique_ptr<void, CvodeFree> mem(CVodeCreate(CV_BDF, ctx.ctx));
  if (!mem || CVodeInit(mem.get(), rhs_fn, t_start, y.get()) != CV_SUCCESS) {
    result.outcome = MatrixOdeOutcome::kSolverFailed;
    result.reason = "CVODE: the integrator could not be set up (out of memory?)";
    return result;
  }
  CVodeSetErrHandlerFn(mem.get(), silent_error_handler, nullptr);
  std::unique_ptr<_generic_N_Vector, VectorFree> abs_tol;
  if (options.abs_tol_matrix.size() > 0) {
    abs_tol.reset(N_VClone(y.get()));
    as_matrix(abs_tol.get(), w.n) = options.abs_tol_matrix;
    CVodeSVtolerances(mem.get(), options.rel_tol, abs_tol.get());
  } else {
    CVodeSStolerances(mem.get(), options.rel_tol, options.abs_tol);
  }
  CVodeSetUserData(mem.get(), &w);
  CVodeSetMaxNumSteps(mem.get(), options.max_steps);
  CVodeSetMaxOrd(mem.get(), options.max_order);
  CVodeSetStopTime(mem.get(), t_end);

  std::unique_ptr<_generic_SUNLinearSolver, LinSolFree> ls;
  std::unique_ptr<_generic_SUNMatrix, MatFree> jac;
  if (options.linear_solver == LinearSolverKind::kNewtonLyapunov) {
    ls.reset(newton_lyapunov_solver(ctx.ctx));
    CVodeSetLinearSolver(mem.get(), ls.get(), nullptr);
    CVodeSetPreconditioner(mem.get(), psetup_fn, psolve_fn);
  } else if (options.linear_solver == LinearSolverKind::kKrylovLyapunov) {
    ls.reset(SUNLinSol_SPGMR(y.get(), SUN_PREC_LEFT, 10, ctx.ctx));
    CVodeSetLinearSolver(mem.get(), ls.get(), nullptr);
    CVodeSetPreconditioner(mem.get(), psetup_fn, psolve_fn);
    CVodeSetJacTimes(mem.get(), jtsetup_fn, jtimes_fn);
  } else {
    jac.reset(SUNDenseMatrix(n2, n2, ctx.ctx));
    ls.reset(SUNLinSol_Dense(y.get(), jac.get(), ctx.ctx));
    CVodeSetLinearSolver(mem.get(), ls.get(), jac.get());
  }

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
    const int flag = CVode(mem.get(), t_end, y.get(), &t, CV_ONE_STEP);
    if (flag < 0) {
      result.t = t;
      if (!w.failure.empty()) {
        result.outcome = MatrixOdeOutcome::kRhsFailed;
        result.reason = w.failure;
        result.t = w.failure_t;
      } else {
        result.outcome = MatrixOdeOutcome::kSolverFailed;
        result.reason = std::string("CVODE: ") + CVodeGetReturnFlagName(flag);
      }
      break;
    }
    w.P = as_matrix(y.get(), w.n);
    if (observer && !observer(t, w.P)) {
      result.outcome = MatrixOdeOutcome::kStoppedByObserver;
      result.t = t;
      break;
    }
    result.t = t;
  }
  P = as_matrix(y.get(), w.n);

  long v = 0;
  CVodeGetNumSteps(mem.get(), &v);
  result.stats.steps = v;
  CVodeGetNumRhsEvals(mem.get(), &v);
  result.stats.rhs_evals = v;
  CVodeGetNumLinIters(mem.get(), &v);
  result.stats.lin_iters = v;
  CVodeGetNumPrecEvals(mem.get(), &v);
  result.stats.prec_setups = v;
  result.stats.prec_solves = w.prec_solves;
  result.stats.jac_products = w.jac_products;
  return result;
}

}  // namespace hale::iqc
