#include "sim/cvode_integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>

#include "common/error.hpp"

namespace hale::sim {

struct CvodeIntegrator::Handles {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;  // CVODE
  void* erk = nullptr;  // ARKODE ERKStep
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  SUNNonlinearSolver nls = nullptr;
  ~Handles() {
    if (mem != nullptr) CVodeFree(&mem);
    if (erk != nullptr) ERKStepFree(&erk);
    if (nls != nullptr) SUNNonlinSolFree(nls);
    if (ls != nullptr) SUNLinSolFree(ls);
    if (A != nullptr) SUNMatDestroy(A);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

namespace {
void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + call + " failed with flag " + std::to_string(flag));
}
}  // namespace

int CvodeIntegrator::callback(double t, void* y, void* ydot, void* user) {
  auto* self = static_cast<CvodeIntegrator*>(user);
  try {
    const Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(static_cast<N_Vector>(y)), self->n_);
    Eigen::Map<Eigen::VectorXd> xd(N_VGetArrayPointer(static_cast<N_Vector>(ydot)), self->n_);
    return self->rhs_(t, x, xd);
  } catch (...) {
    self->pending_ = std::current_exception();
    return -1;
  }
}

CvodeIntegrator::CvodeIntegrator(int n_states, RightHandSide rhs, const IntegratorOptions& options)
    : n_(n_states), rhs_(std::move(rhs)), options_(options), h_(std::make_unique<Handles>()) {
  HALE_DEMAND(n_ > 0, "integrator needs at least one state");
  check(SUNContext_Create(nullptr, &h_->ctx), "SUNContext_Create");
  h_->y = N_VNew_Serial(n_, h_->ctx);
  N_VConst(0.0, h_->y);
  N_Vector atol = nullptr;
  if (options_.absolute_tolerance_scales.size() != 0) {
    HALE_DEMAND(options_.absolute_tolerance_scales.size() == n_, "one tolerance scale per state");
    atol = N_VNew_Serial(n_, h_->ctx);
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(atol), n_) =
        options_.absolute_tolerance * options_.absolute_tolerance_scales;
  }
  if (options_.method == IntegrationMethod::kRungeKutta) {
    h_->erk = ERKStepCreate(
        [](sunrealtype t, N_Vector y, N_Vector yd, void* u) { return callback(t, y, yd, u); }, 0.0,
        h_->y, h_->ctx);
    if (h_->erk == nullptr) throw std::runtime_error("ARKODE: ERKStepCreate failed");
    check(ERKStepSetUserData(h_->erk, this), "ERKStepSetUserData");
    const int tol = atol == nullptr
                        ? ERKStepSStolerances(h_->erk, options_.relative_tolerance, options_.absolute_tolerance)
                        : ERKStepSVtolerances(h_->erk, options_.relative_tolerance, atol);
    if (atol != nullptr) N_VDestroy(atol);
    check(tol, "ERKStepSVtolerances");
    check(ERKStepSetTableNum(h_->erk, ARKODE_CASH_KARP_6_4_5), "ERKStepSetTableNum");
    check(ERKStepSetMaxNumSteps(h_->erk, options_.max_steps_per_call), "ERKStepSetMaxNumSteps");
    if (options_.max_step_s > 0.0) check(ERKStepSetMaxStep(h_->erk, options_.max_step_s), "ERKStepSetMaxStep");
    return;
  }
  const int lmm = options_.method == IntegrationMethod::kBdf ? CV_BDF : CV_ADAMS;
  h_->mem = CVodeCreate(lmm, h_->ctx);
  if (h_->mem == nullptr) throw std::runtime_error("CVODE: CVodeCreate failed");
  check(CVodeInit(h_->mem,
                  [](sunrealtype t, N_Vector y, N_Vector yd, void* u) {
                    return callback(t, y, yd, u);
                  },
                  0.0, h_->y),
        "CVodeInit");
  check(CVodeSetUserData(h_->mem, this), "CVodeSetUserData");
  const int tol = atol == nullptr
                      ? CVodeSStolerances(h_->mem, options_.relative_tolerance, options_.absolute_tolerance)
                      : CVodeSVtolerances(h_->mem, options_.relative_tolerance, atol);  // copies atol
  if (atol != nullptr) N_VDestroy(atol);
  check(tol, "CVodeSVtolerances");
  check(CVodeSetMaxNumSteps(h_->mem, options_.max_steps_per_call), "CVodeSetMaxNumSteps");
  if (options_.max_step_s > 0.0) check(CVodeSetMaxStep(h_->mem, options_.max_step_s), "CVodeSetMaxStep");
  if (options_.max_order > 0) check(CVodeSetMaxOrd(h_->mem, options_.max_order), "CVodeSetMaxOrd");
  if (options_.method == IntegrationMethod::kAdams) {
    // Non-stiff: functional iteration needs no Jacobian (cheap restarts at every FCS sample).
    h_->nls = SUNNonlinSol_FixedPoint(h_->y, 0, h_->ctx);
    check(CVodeSetNonlinearSolver(h_->mem, h_->nls), "CVodeSetNonlinearSolver");
  } else {
    h_->A = SUNDenseMatrix(n_, n_, h_->ctx);
    h_->ls = SUNLinSol_Dense(h_->y, h_->A, h_->ctx);
    check(CVodeSetLinearSolver(h_->mem, h_->ls, h_->A), "CVodeSetLinearSolver");
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::reinitialise(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) {
  HALE_DEMAND(x0.size() == n_, "state size mismatch in reinitialise");
  // CVodeReInit resets CVODE's counters: keep the totals of the finished segments.
  accumulated_ = stats();
  ++accumulated_.reinitialisations;
  sunrealtype last_step = 0.0;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(h_->y), n_) = x0;
  if (h_->erk != nullptr) {
    if (options_.warm_start) ERKStepGetCurrentStep(h_->erk, &last_step);
    check(ERKStepReInit(h_->erk,
                        [](sunrealtype t, N_Vector y, N_Vector yd, void* u) { return callback(t, y, yd, u); },
                        t0, h_->y),
          "ERKStepReInit");
    if (last_step > 0.0) check(ERKStepSetInitStep(h_->erk, last_step), "ERKStepSetInitStep");
    return;
  }
  if (options_.warm_start) CVodeGetLastStep(h_->mem, &last_step);
  check(CVodeReInit(h_->mem, t0, h_->y), "CVodeReInit");
  // Warm start: begin where the previous segment's step size ended instead of CVODE's cautious
  // estimate, which costs several tiny steps at every restart.
  if (last_step > 0.0) check(CVodeSetInitStep(h_->mem, last_step), "CVodeSetInitStep");
}

std::string CvodeIntegrator::advance(double t_stop, Eigen::VectorXd& x, double& t_reached) {
  sunrealtype t = 0.0;
  pending_ = nullptr;
  int flag = 0;
  if (h_->erk != nullptr) {
    check(ERKStepSetStopTime(h_->erk, t_stop), "ERKStepSetStopTime");
    flag = ERKStepEvolve(h_->erk, t_stop, h_->y, &t, ARK_NORMAL);
  } else {
    check(CVodeSetStopTime(h_->mem, t_stop), "CVodeSetStopTime");
    flag = CVode(h_->mem, t_stop, h_->y, &t, CV_NORMAL);
  }
  if (pending_) std::rethrow_exception(pending_);
  x = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(h_->y), n_);
  t_reached = t;
  if (flag >= 0) return {};
  if (h_->erk != nullptr) return std::string("ARKODE: ") + ERKStepGetReturnFlagName(flag);
  return std::string("CVODE: ") + CVodeGetReturnFlagName(flag);
}

IntegratorStats CvodeIntegrator::stats() const {
  if (h_->erk != nullptr) {
    long steps = 0, rhs = 0, etf = 0;
    ERKStepGetNumSteps(h_->erk, &steps);
    ERKStepGetNumRhsEvals(h_->erk, &rhs);
    ERKStepGetNumErrTestFails(h_->erk, &etf);
    IntegratorStats s = accumulated_;
    s.steps += steps;
    s.rhs_evaluations += rhs;
    s.error_test_failures += etf;
    return s;
  }
  long steps = 0, rhs = 0, lsetups = 0, etf = 0, nni = 0, ncf = 0, nje = 0;
  CVodeGetNumSteps(h_->mem, &steps);
  CVodeGetNumRhsEvals(h_->mem, &rhs);
  CVodeGetNumLinSolvSetups(h_->mem, &lsetups);
  CVodeGetNumErrTestFails(h_->mem, &etf);
  CVodeGetNumNonlinSolvIters(h_->mem, &nni);
  CVodeGetNumNonlinSolvConvFails(h_->mem, &ncf);
  if (options_.method == IntegrationMethod::kBdf) CVodeGetNumJacEvals(h_->mem, &nje);
  long rhs_ls = 0;
  if (options_.method == IntegrationMethod::kBdf) CVodeGetNumLinRhsEvals(h_->mem, &rhs_ls);
  IntegratorStats s = accumulated_;
  s.steps += steps;
  s.rhs_evaluations += rhs + rhs_ls;
  s.linear_setups += lsetups;
  s.jacobian_evaluations += nje;
  s.error_test_failures += etf;
  s.nonlinear_iterations += nni;
  s.nonlinear_failures += ncf;
  return s;
}

}  // namespace hale::sim
