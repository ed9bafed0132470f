#include "common/ode_solver.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <arkode/arkode_erkstep.h>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <utility>

#include "common/error.hpp"

namespace hale {

// Declared first, freed last: the integrator memory before the solvers it uses, everything before
// the context. Owned by a member of OdeSolver, so a constructor that throws frees what it made.
struct OdeSolver::Handles {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector atol = nullptr;  // the solver keeps its own copy; this one lives as long as the solver
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  SUNNonlinearSolver nls = nullptr;
  void* mem = nullptr;  // CVODE
  void* erk = nullptr;  // ARKODE ERKStep
  Handles() = default;
  Handles(const Handles&) = delete;
  Handles& operator=(const Handles&) = delete;
  ~Handles() {
    if (mem != nullptr) CVodeFree(&mem);
    if (erk != nullptr) ERKStepFree(&erk);
    if (nls != nullptr) SUNNonlinSolFree(nls);
    if (ls != nullptr) SUNLinSolFree(ls);
    if (A != nullptr) SUNMatDestroy(A);
    if (atol != nullptr) N_VDestroy(atol);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

namespace {

template <class Handle>
Handle require(Handle made, const char* call) {
  if (made == nullptr) throw std::runtime_error(std::string("SUNDIALS: ") + call + " made nothing");
  return made;
}

std::string return_flag_name(long flag, bool runge_kutta) {
  // The SUNDIALS functions return a string the caller must free.
  const std::unique_ptr<char, decltype(&std::free)> name(
      runge_kutta ? ERKStepGetReturnFlagName(flag) : CVodeGetReturnFlagName(flag), &std::free);
  return std::string(runge_kutta ? "ARKODE: " : "CVODE: ") + (name ? name.get() : "?");
}

// The linear solver of OdeIteration::kNewtonPreconditioner: a SUNLinearSolver of the iterative
// type whose "iteration" is one application of the preconditioner. The shift gamma is the
// preconditioner's business, so a change of gamma needs no new setup.
struct PreconditionerOnlyContent {
  void* p_data = nullptr;
  SUNPSetupFn p_setup = nullptr;
  SUNPSolveFn p_solve = nullptr;
  int last_flag = 0;
};

PreconditionerOnlyContent* content_of(SUNLinearSolver s) {
  return static_cast<PreconditionerOnlyContent*>(s->content);
}

SUNLinearSolver_Type po_gettype(SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; }
SUNLinearSolver_ID po_getid(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int po_setatimes(SUNLinearSolver, void*, SUNATimesFn) { return SUNLS_SUCCESS; }
int po_setpreconditioner(SUNLinearSolver s, void* p_data, SUNPSetupFn setup, SUNPSolveFn solve) {
  content_of(s)->p_data = p_data;
  content_of(s)->p_setup = setup;
  content_of(s)->p_solve = solve;
  return SUNLS_SUCCESS;
}
int po_setscalingvectors(SUNLinearSolver, N_Vector, N_Vector) { return SUNLS_SUCCESS; }
int po_setzeroguess(SUNLinearSolver, sunbooleantype) { return SUNLS_SUCCESS; }
int po_initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
int po_setup(SUNLinearSolver s, SUNMatrix) {
  auto* c = content_of(s);
  if (c->p_setup == nullptr) return c->last_flag = SUNLS_SUCCESS;
  const int flag = c->p_setup(c->p_data);
  c->last_flag =
      flag == 0 ? SUNLS_SUCCESS : (flag > 0 ? SUNLS_PSET_FAIL_REC : SUNLS_PSET_FAIL_UNREC);
  return c->last_flag;
}
int po_solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype tol) {
  auto* c = content_of(s);
  if (c->p_solve == nullptr) return c->last_flag = SUNLS_PSOLVE_NULL;
  const int flag = c->p_solve(c->p_data, b, x, tol, SUN_PREC_LEFT);
  c->last_flag =
      flag == 0 ? SUNLS_SUCCESS : (flag > 0 ? SUNLS_PSOLVE_FAIL_REC : SUNLS_PSOLVE_FAIL_UNREC);
  return c->last_flag;
}
int po_numiters(SUNLinearSolver) { return 1; }
sunrealtype po_resnorm(SUNLinearSolver) { return 0.0; }
sunindextype po_lastflag(SUNLinearSolver s) { return content_of(s)->last_flag; }
int po_space(SUNLinearSolver, long* lenrw, long* leniw) {
  *lenrw = 0;
  *leniw = 0;
  return SUNLS_SUCCESS;
}
int po_free(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete content_of(s);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

SUNLinearSolver preconditioner_only_solver(SUNContext ctx) {
  SUNLinearSolver s = require(SUNLinSolNewEmpty(ctx), "SUNLinSolNewEmpty");
  s->content = new PreconditionerOnlyContent();
  s->ops->gettype = po_gettype;
  s->ops->getid = po_getid;
  s->ops->setatimes = po_setatimes;
  s->ops->setpreconditioner = po_setpreconditioner;
  s->ops->setscalingvectors = po_setscalingvectors;
  s->ops->setzeroguess = po_setzeroguess;
  s->ops->initialize = po_initialize;
  s->ops->setup = po_setup;
  s->ops->solve = po_solve;
  s->ops->numiters = po_numiters;
  s->ops->resnorm = po_resnorm;
  s->ops->lastflag = po_lastflag;
  s->ops->space = po_space;
  s->ops->free = po_free;
  return s;
}

}  // namespace

// The C callbacks: each runs its OdeFunctions member inside guarded().
struct OdeSolver::Callbacks {
  template <class Call>
  static int guarded(void* user, Call&& call) noexcept {
    auto& solver = *static_cast<OdeSolver*>(user);
    // After an exception no user code runs until advance() returns. SUNDIALS 6.4's fixed-point
    // iteration takes an unrecoverable right-hand side failure for a convergence failure and
    // retries with smaller steps: failing at once makes it give up after a few.
    if (solver.pending_) return -1;
    try {
      return call(solver);
    } catch (...) {
      if (!solver.pending_) solver.pending_ = std::current_exception();
      return -1;  // unrecoverable: the solver returns at once and advance() rethrows
    }
  }
  static Eigen::Map<Eigen::VectorXd> view(const OdeSolver& solver, N_Vector v) {
    return {N_VGetArrayPointer(v), solver.n_};
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    return guarded(user,
                   [&](OdeSolver& s) { return s.functions_.rhs(t, view(s, y), view(s, ydot)); });
  }
  static int jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector,
                      N_Vector, N_Vector) {
    return guarded(user, [&](OdeSolver& s) {
      // SUNDIALS dense matrices are column-major like Eigen's default.
      Eigen::Map<Eigen::MatrixXd> jac(SUNDenseMatrix_Data(J), SUNDenseMatrix_Rows(J),
                                      SUNDenseMatrix_Columns(J));
      return s.functions_.jacobian(t, view(s, y), jac);
    });
  }
  static int preconditioner_setup(sunrealtype t, N_Vector y, N_Vector, sunbooleantype jok,
                                  sunbooleantype* jcur, sunrealtype gamma, void* user) {
    return guarded(user, [&](OdeSolver& s) {
      bool updated = *jcur == SUNTRUE;  // unchanged unless the setup says otherwise
      const int flag =
          s.functions_.preconditioner_setup(t, view(s, y), jok == SUNTRUE, updated, gamma);
      *jcur = updated ? SUNTRUE : SUNFALSE;
      return flag;
    });
  }
  static int preconditioner_solve(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector z,
                                  sunrealtype gamma, sunrealtype, int, void* user) {
    return guarded(user, [&](OdeSolver& s) {
      return s.functions_.preconditioner_solve(view(s, r), view(s, z), gamma);
    });
  }
  static int jacobian_times_setup(sunrealtype t, N_Vector y, N_Vector, void* user) {
    return guarded(user,
                   [&](OdeSolver& s) { return s.functions_.jacobian_times_setup(t, view(s, y)); });
  }
  static int jacobian_times(N_Vector v, N_Vector jv, sunrealtype, N_Vector, N_Vector, void* user,
                            N_Vector) {
    return guarded(
        user, [&](OdeSolver& s) { return s.functions_.jacobian_times(view(s, v), view(s, jv)); });
  }
  static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
    return guarded(user, [&](OdeSolver& s) {
      return s.functions_.roots(t, view(s, y),
                                Eigen::Map<Eigen::VectorXd>(g, s.functions_.root_count));
    });
  }
  // Prints like SUNDIALS' own handler (when asked to) and keeps the last error's text for the
  // exception of a failed setup call.
  static void message(int code, const char* module, const char* function, char* text, void* user) {
    auto& solver = *static_cast<OdeSolver*>(user);
    if (solver.options_.print_solver_messages) {
      std::fprintf(stderr, "\n[%s %s]  %s\n", module, code < 0 ? "ERROR" : "WARNING", function);
      std::fprintf(stderr, "  %s\n\n", text);
    }
    if (code >= 0) return;
    try {
      solver.last_error_ = text;
    } catch (...) {  // out of memory: the exception then lacks the solver's text
    }
  }
};

OdeSolver::OdeSolver(OdeFunctions functions, double t0, const ConstOdeVector& y0,
                     const OdeSolverOptions& options)
    : n_(static_cast<int>(y0.size())),
      functions_(std::move(functions)),
      options_(options),
      h_(std::make_unique<Handles>()) {
  HALE_DEMAND(n_ > 0, "an ODE solver needs at least one state");
  HALE_DEMAND(static_cast<bool>(functions_.rhs), "an ODE solver needs a right-hand side");
  HALE_DEMAND(functions_.root_count == 0 || functions_.roots, "root functions missing");
  check(SUNContext_Create(nullptr, &h_->ctx), "SUNContext_Create");
  h_->y = require(N_VNew_Serial(n_, h_->ctx), "N_VNew_Serial");
  if (options_.customise_vector) options_.customise_vector(h_->y);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(h_->y), n_) = y0;
  if (options_.absolute_tolerances.size() != 0) {
    HALE_DEMAND(options_.absolute_tolerances.size() == n_, "one absolute tolerance per state");
    h_->atol = require(N_VClone(h_->y), "N_VClone");
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(h_->atol), n_) = options_.absolute_tolerances;
  }
  if (is_runge_kutta()) {
    set_up_runge_kutta(t0);
  } else {
    set_up_cvode(t0);
  }
}

OdeSolver::~OdeSolver() = default;

void OdeSolver::check(int flag, const char* call) const {
  if (flag >= 0) return;
  std::string what = std::string("SUNDIALS: ") + call + " failed with flag " + std::to_string(flag);
  if (!last_error_.empty()) what += " (" + last_error_ + ")";
  throw std::runtime_error(what);
}

void OdeSolver::set_up_runge_kutta(double t0) {
  void*& erk = h_->erk;
  erk = require(ERKStepCreate(Callbacks::rhs, t0, h_->y, h_->ctx), "ERKStepCreate");
  check(ERKStepSetErrHandlerFn(erk, Callbacks::message, this), "ERKStepSetErrHandlerFn");
  check(ERKStepSetUserData(erk, this), "ERKStepSetUserData");
  const double rtol = options_.relative_tolerance;
  if (h_->atol == nullptr) {
    check(ERKStepSStolerances(erk, rtol, options_.absolute_tolerance), "ERKStepSStolerances");
  } else {
    check(ERKStepSVtolerances(erk, rtol, h_->atol), "ERKStepSVtolerances");
  }
  // Six stages and no first-same-as-last stage to lose at the frequent restarts.
  check(ERKStepSetTableNum(erk, ARKODE_CASH_KARP_6_4_5), "ERKStepSetTableNum");
  check(ERKStepSetMaxNumSteps(erk, options_.max_steps_per_call), "ERKStepSetMaxNumSteps");
  if (options_.max_step > 0.0)
    check(ERKStepSetMaxStep(erk, options_.max_step), "ERKStepSetMaxStep");
  if (functions_.root_count > 0)
    check(ERKStepRootInit(erk, functions_.root_count, Callbacks::roots), "ERKStepRootInit");
}

void OdeSolver::set_up_cvode(double t0) {
  void*& mem = h_->mem;
  mem = require(CVodeCreate(options_.method == OdeMethod::kBdf ? CV_BDF : CV_ADAMS, h_->ctx),
                "CVodeCreate");
  check(CVodeSetErrHandlerFn(mem, Callbacks::message, this), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem, Callbacks::rhs, t0, h_->y), "CVodeInit");
  check(CVodeSetUserData(mem, this), "CVodeSetUserData");
  const double rtol = options_.relative_tolerance;
  if (h_->atol == nullptr) {
    check(CVodeSStolerances(mem, rtol, options_.absolute_tolerance), "CVodeSStolerances");
  } else {
    check(CVodeSVtolerances(mem, rtol, h_->atol), "CVodeSVtolerances");
  }
  check(CVodeSetMaxNumSteps(mem, options_.max_steps_per_call), "CVodeSetMaxNumSteps");
  if (options_.max_step > 0.0) check(CVodeSetMaxStep(mem, options_.max_step), "CVodeSetMaxStep");
  if (options_.max_order > 0) check(CVodeSetMaxOrd(mem, options_.max_order), "CVodeSetMaxOrd");
  set_up_iteration();
  if (functions_.root_count > 0)
    check(CVodeRootInit(mem, functions_.root_count, Callbacks::roots), "CVodeRootInit");
}

void OdeSolver::set_up_iteration() {
  void* mem = h_->mem;
  const auto n = static_cast<sunindextype>(n_);
  switch (options_.iteration) {
    case OdeIteration::kFixedPoint:
      h_->nls = require(SUNNonlinSol_FixedPoint(h_->y, 0, h_->ctx), "SUNNonlinSol_FixedPoint");
      check(CVodeSetNonlinearSolver(mem, h_->nls), "CVodeSetNonlinearSolver");
      return;
    case OdeIteration::kNewtonDense:
      h_->A = require(SUNDenseMatrix(n, n, h_->ctx), "SUNDenseMatrix");
      h_->ls = require(SUNLinSol_Dense(h_->y, h_->A, h_->ctx), "SUNLinSol_Dense");
      check(CVodeSetLinearSolver(mem, h_->ls, h_->A), "CVodeSetLinearSolver");
      if (functions_.jacobian) check(CVodeSetJacFn(mem, Callbacks::jacobian), "CVodeSetJacFn");
      return;
    case OdeIteration::kNewtonGmres: {
      const int preconditioning = functions_.preconditioner_solve ? SUN_PREC_LEFT : SUN_PREC_NONE;
      h_->ls = require(SUNLinSol_SPGMR(h_->y, preconditioning, options_.krylov_dimension, h_->ctx),
                       "SUNLinSol_SPGMR");
      check(CVodeSetLinearSolver(mem, h_->ls, nullptr), "CVodeSetLinearSolver");
      if (functions_.preconditioner_solve) set_up_preconditioner();
      if (functions_.jacobian_times) {
        check(CVodeSetJacTimes(
                  mem, functions_.jacobian_times_setup ? Callbacks::jacobian_times_setup : nullptr,
                  Callbacks::jacobian_times),
              "CVodeSetJacTimes");
      }
      return;
    }
    case OdeIteration::kNewtonPreconditioner:
      HALE_DEMAND(static_cast<bool>(functions_.preconditioner_solve),
                  "kNewtonPreconditioner needs a preconditioner solve");
      h_->ls = preconditioner_only_solver(h_->ctx);
      check(CVodeSetLinearSolver(mem, h_->ls, nullptr), "CVodeSetLinearSolver");
      set_up_preconditioner();
      return;
  }
}

void OdeSolver::set_up_preconditioner() {
  check(CVodeSetPreconditioner(
            h_->mem, functions_.preconditioner_setup ? Callbacks::preconditioner_setup : nullptr,
            Callbacks::preconditioner_solve),
        "CVodeSetPreconditioner");
}

void OdeSolver::reinitialise(double t0, const ConstOdeVector& y0) {
  HALE_DEMAND(y0.size() == n_, "state size mismatch in reinitialise");
  last_error_.clear();
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(h_->y), n_) = y0;
  sunrealtype last_step = 0.0;
  if (is_runge_kutta()) {
    if (options_.warm_start)
      check(ERKStepGetCurrentStep(h_->erk, &last_step), "ERKStepGetCurrentStep");
    check(ERKStepReInit(h_->erk, Callbacks::rhs, t0, h_->y), "ERKStepReInit");
    if (last_step > 0.0) check(ERKStepSetInitStep(h_->erk, last_step), "ERKStepSetInitStep");
    return;
  }
  if (options_.warm_start) check(CVodeGetLastStep(h_->mem, &last_step), "CVodeGetLastStep");
  check(CVodeReInit(h_->mem, t0, h_->y), "CVodeReInit");
  // Warm start: begin where the previous segment's step size ended instead of CVODE's cautious
  // estimate, which costs several tiny steps at every restart.
  if (last_step > 0.0) check(CVodeSetInitStep(h_->mem, last_step), "CVodeSetInitStep");
}

void OdeSolver::set_stop_time(double t_stop) {
  last_error_.clear();
  if (is_runge_kutta()) {
    check(ERKStepSetStopTime(h_->erk, t_stop), "ERKStepSetStopTime");
  } else {
    check(CVodeSetStopTime(h_->mem, t_stop), "CVodeSetStopTime");
  }
}

OdeAdvance OdeSolver::advance(double t_out) { return integrate(t_out, false); }

OdeAdvance OdeSolver::step(double t_out) { return integrate(t_out, true); }

OdeAdvance OdeSolver::integrate(double t_out, bool one_step) {
  last_error_.clear();
  pending_ = nullptr;
  sunrealtype t = 0.0;
  int flag = 0;
  int root_return = 0;
  if (is_runge_kutta()) {
    flag = ERKStepEvolve(h_->erk, t_out, h_->y, &t, one_step ? ARK_ONE_STEP : ARK_NORMAL);
    root_return = ARK_ROOT_RETURN;
  } else {
    flag = CVode(h_->mem, t_out, h_->y, &t, one_step ? CV_ONE_STEP : CV_NORMAL);
    root_return = CV_ROOT_RETURN;
  }
  if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
  OdeAdvance out;
  out.t = t;
  out.root_found = flag == root_return;
  if (flag < 0) out.failure = return_flag_name(flag, is_runge_kutta());
  return out;
}

Eigen::Map<const Eigen::VectorXd> OdeSolver::state() const {
  return {N_VGetArrayPointer(h_->y), n_};
}

std::vector<int> OdeSolver::roots_found() const {
  std::vector<int> directions(static_cast<std::size_t>(functions_.root_count), 0);
  if (directions.empty()) return directions;
  if (is_runge_kutta()) {
    check(ERKStepGetRootInfo(h_->erk, directions.data()), "ERKStepGetRootInfo");
  } else {
    check(CVodeGetRootInfo(h_->mem, directions.data()), "CVodeGetRootInfo");
  }
  return directions;
}

OdeSolverStats OdeSolver::stats() const {
  OdeSolverStats s;
  if (is_runge_kutta()) {
    check(ERKStepGetNumSteps(h_->erk, &s.steps), "ERKStepGetNumSteps");
    check(ERKStepGetNumRhsEvals(h_->erk, &s.rhs_evaluations), "ERKStepGetNumRhsEvals");
    check(ERKStepGetNumErrTestFails(h_->erk, &s.error_test_failures), "ERKStepGetNumErrTestFails");
    return s;
  }
  void* mem = h_->mem;
  check(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps");
  check(CVodeGetNumRhsEvals(mem, &s.rhs_evaluations), "CVodeGetNumRhsEvals");
  check(CVodeGetNumLinSolvSetups(mem, &s.linear_setups), "CVodeGetNumLinSolvSetups");
  check(CVodeGetNumErrTestFails(mem, &s.error_test_failures), "CVodeGetNumErrTestFails");
  check(CVodeGetNumNonlinSolvIters(mem, &s.nonlinear_iterations), "CVodeGetNumNonlinSolvIters");
  check(CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_failures),
        "CVodeGetNumNonlinSolvConvFails");
  if (h_->ls == nullptr) return s;  // the linear solver's counters exist only with one
  check(CVodeGetNumJacEvals(mem, &s.jacobian_evaluations), "CVodeGetNumJacEvals");
  check(CVodeGetNumLinRhsEvals(mem, &s.linear_solver_rhs_evaluations), "CVodeGetNumLinRhsEvals");
  check(CVodeGetNumLinIters(mem, &s.linear_iterations), "CVodeGetNumLinIters");
  check(CVodeGetNumPrecEvals(mem, &s.preconditioner_setups), "CVodeGetNumPrecEvals");
  return s;
}

}  // namespace hale
