#include "iqc/vector_ode.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <memory>

namespace hale::iqc {
namespace {

struct Data {
  const VectorOdeFunctions* f = nullptr;
  Eigen::Index n = 0;
  Eigen::VectorXd x, xdot;
  Eigen::MatrixXd J;
};

int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<Data*>(user);
  d->x = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y), d->n);
  d->f->rhs(t, d->x, d->xdot);
  if (!d->xdot.allFinite()) return -1;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ydot), d->n) = d->xdot;
  return 0;
}

int jac_fn(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user, N_Vector, N_Vector,
           N_Vector) {
  auto* d = static_cast<Data*>(user);
  d->x = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y), d->n);
  d->f->jacobian(t, d->x, d->J);
  // SUNDIALS dense matrices are column-major like Eigen's default.
  Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(J), d->n, d->n) = d->J;
  return 0;
}

void silent(int, const char*, const char*, char*, void*) {}

}  // namespace

VectorOdeResult integrate_vector_ode(const VectorOdeFunctions& f, const Eigen::VectorXd& x0,
                                     const std::vector<double>& times, double rel_tol,
                                     double abs_tol) {
  VectorOdeResult out;
  Data d;
  d.f = &f;
  d.n = x0.size();
  out.states.push_back(x0);
  if (times.size() < 2) return out;
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(static_cast<sunindextype>(d.n), ctx);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y), d.n) = x0;
  void* mem = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix(static_cast<sunindextype>(d.n), static_cast<sunindextype>(d.n), ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(y, A, ctx);
  CVodeSetErrHandlerFn(mem, silent, nullptr);
  CVodeInit(mem, rhs_fn, times.front(), y);
  CVodeSStolerances(mem, rel_tol, abs_tol);
  CVodeSetUserData(mem, &d);
  // One budget for the whole integration (CVODE's counts the steps of one call, and there is a
  // call per output time): no adjoint or worst-case signal of this engine needs more.
  constexpr long kMaxTotalSteps = 1000000;
  CVodeSetMaxNumSteps(mem, kMaxTotalSteps);
  CVodeSetLinearSolver(mem, ls, A);
  CVodeSetJacFn(mem, jac_fn);
  CVodeSetStopTime(mem, times.back());
  double t = times.front();
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] == t) {
      out.states.push_back(out.states.back());
      continue;
    }
    const int flag = CVode(mem, times[i], y, &t, CV_NORMAL);
    if (flag < 0) {
      out.ok = false;
      out.reason = std::string("CVODE: ") + CVodeGetReturnFlagName(flag);
      break;
    }
    out.states.emplace_back(Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y), d.n));
    long steps = 0;
    CVodeGetNumSteps(mem, &steps);
    if (steps > kMaxTotalSteps && i + 1 < times.size()) {
      out.ok = false;
      out.reason = "CVODE: step budget of " + std::to_string(kMaxTotalSteps) +
                   " steps spent at t = " + std::to_string(t);
      break;
    }
  }
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return out;
}

}  // namespace hale::iqc
