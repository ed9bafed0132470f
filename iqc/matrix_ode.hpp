#pragma once
// Stiff integration of symmetric matrix differential equations P' = F(t, P) whose Jacobian is a
// Lyapunov operator E -> K(t,P)' E + E K(t,P) (Riccati and Lyapunov differential equations).
// CVODE's variable-order BDF with a matrix-free GMRES: the Jacobian-vector product is exact and
// the preconditioner is the exact Newton matrix at the last setup, solved by Bartels-Stewart in
// O(n^3) instead of the O(n^6) dense factorisation of the n^2-by-n^2 Newton matrix. The dense
// direct solver with difference-quotient Jacobian is kept as an option to compare against.
#include <Eigen/Core>

#include <functional>
#include <string>

namespace hale::iqc {

enum class LinearSolverKind { kNewtonLyapunov, kKrylovLyapunov, kDense };

struct MatrixOdeOptions {
  double rel_tol = 1e-7;
  double abs_tol = 1e-12;  // absolute tolerance on each entry of P
  // Per-entry absolute tolerances (n x n, positive) in place of abs_tol when not empty: entries
  // of P that belong to states of very different sizes need tolerances of their own.
  Eigen::MatrixXd abs_tol_matrix;
  long max_steps = 100000;
  // BDF order limit. Measured on the 20-state example (docs/iqc.md): the step count is set by
  // accuracy, not stability, and order 5 needs the fewest steps.
  int max_order = 5;
  LinearSolverKind linear_solver = LinearSolverKind::kNewtonLyapunov;
};

// The right-hand side and Jacobian factor. Each returns an empty string on success, or the
// reason the equation cannot be evaluated at (t, P) (for example R not negative definite).
class MatrixOde {
 public:
  virtual ~MatrixOde() = default;
  virtual std::string rhs(double t, const Eigen::MatrixXd& P, Eigen::MatrixXd& F) = 0;
  virtual std::string jacobian(double t, const Eigen::MatrixXd& P, Eigen::MatrixXd& K) = 0;
};

struct MatrixOdeStats {
  long steps = 0;
  long rhs_evals = 0;
  long lin_iters = 0;
  long prec_setups = 0;
  long prec_solves = 0;
  long jac_products = 0;
};

// kStepLimit: options.max_steps steps taken before t_end (reason says where).
enum class MatrixOdeOutcome {
  kReachedEnd,
  kStoppedByObserver,
  kRhsFailed,
  kSolverFailed,
  kStepLimit
};

struct MatrixOdeResult {
  MatrixOdeOutcome outcome = MatrixOdeOutcome::kReachedEnd;
  double t = 0.0;      // time reached
  std::string reason;  // for the failure outcomes
  MatrixOdeStats stats;
};

// Called after every internal step with (t, P); returning false stops the integration.
using StepObserver = std::function<bool(double t, const Eigen::MatrixXd& P)>;

// Integrates from (t_start, P0) to t_end (either direction). P holds the final value.
MatrixOdeResult integrate_matrix_ode(MatrixOde& ode, double t_start, double t_end,
                                     Eigen::MatrixXd& P, const MatrixOdeOptions& options,
                                     const StepObserver& observer);

}  // namespace hale::iqc
