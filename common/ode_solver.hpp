#pragma once
// The one owner of a SUNDIALS integration, for sim/ and iqc/ alike: CVODE's BDF (stiff) and Adams
// (non-stiff multistep) and ARKODE's explicit Runge-Kutta (ERKStep, Cash-Karp 5(4)).
// - One SUNContext per solver; every handle (context, state and tolerance vectors, matrix, linear
//   and nonlinear solver, integrator memory) is owned, so a throwing setup leaks nothing.
// - Every return flag is checked: a failed call throws std::runtime_error naming the call, its
//   flag and the solver's own message.
// - No exception crosses a C callback: it is caught, remembered, the solver is told to stop (an
//   unrecoverable return) and advance() rethrows it once the solver has returned.
#include <Eigen/Core>
#include <sundials/sundials_nvector.h>

#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hale {

enum class OdeMethod { kBdf, kAdams, kRungeKutta };

// How CVODE solves the implicit equation of a step (kRungeKutta has none).
enum class OdeIteration {
  kFixedPoint,   // functional iteration: no Jacobian, cheap restarts (non-stiff problems)
  kNewtonDense,  // Newton, dense direct solve; Jacobian from `jacobian` or difference quotients
  kNewtonGmres,  // Newton, GMRES; J v from `jacobian_times` or difference quotients
  // Modified Newton whose linear solve is one preconditioner solve: for a preconditioner that is
  // the exact Newton matrix I - gamma J of the last setup (CVODE treats it like a direct solver
  // with a stale Jacobian and asks for a new setup when Newton converges slowly).
  kNewtonPreconditioner,
};

using OdeVector = Eigen::Ref<Eigen::VectorXd>;
using ConstOdeVector = Eigen::Ref<const Eigen::VectorXd>;

// Every callback returns 0 on success, > 0 for a recoverable failure (the solver retries with a
// smaller step or a fresh setup) and < 0 to stop; a thrown exception stops the solver too.
using OdeRightHandSide = std::function<int(double t, const ConstOdeVector& y, OdeVector ydot)>;

struct OdeFunctions {
  OdeRightHandSide rhs;  // required
  // kNewtonDense: the Jacobian df/dy (empty: difference quotients).
  std::function<int(double t, const ConstOdeVector& y, Eigen::Ref<Eigen::MatrixXd> jacobian)>
      jacobian;
  // kNewtonGmres (optional) and kNewtonPreconditioner (required): prepares the solve of
  // (I - gamma J) z = r. `jacobian_ok`: the Jacobian data of the last setup may be reused; set
  // `jacobian_updated` when it was evaluated afresh.
  std::function<int(double t, const ConstOdeVector& y, bool jacobian_ok, bool& jacobian_updated,
                    double gamma)>
      preconditioner_setup;
  std::function<int(const ConstOdeVector& r, OdeVector z, double gamma)> preconditioner_solve;
  // kNewtonGmres: the product J v (empty: difference quotients), after a setup at (t, y).
  std::function<int(double t, const ConstOdeVector& y)> jacobian_times_setup;
  std::function<int(const ConstOdeVector& v, OdeVector jv)> jacobian_times;
  // Root functions g(t, y) (root_count of them): advance() stops where one changes sign.
  int root_count = 0;
  std::function<int(double t, const ConstOdeVector& y, OdeVector g)> roots;
};

struct OdeSolverOptions {
  OdeMethod method = OdeMethod::kBdf;
  OdeIteration iteration = OdeIteration::kNewtonDense;  // CVODE methods only
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  // One absolute tolerance per state in place of absolute_tolerance when not empty.
  Eigen::VectorXd absolute_tolerances;
  long max_steps_per_call = 500;      // SUNDIALS' default
  double max_step = 0.0;              // 0: no limit
  int max_order = 0;                  // CVODE only; 0: its default (12 Adams, 5 BDF)
  int krylov_dimension = 10;          // kNewtonGmres
  bool warm_start = false;            // reinitialise() begins with the last step size before it
  bool print_solver_messages = true;  // the solver's errors and warnings on stderr
  // Applied to the state vector before the solver clones its work vectors from it: the clones
  // inherit its operations (iqc's compiled N_Vector kernels).
  std::function<void(N_Vector)> customise_vector;
};

struct OdeSolverStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long linear_solver_rhs_evaluations = 0;  // difference quotients of the linear solver
  long linear_setups = 0;
  long jacobian_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_failures = 0;
  long linear_iterations = 0;
  long preconditioner_setups = 0;
};

struct OdeAdvance {
  double t = 0.0;           // time reached
  bool root_found = false;  // stopped at a root of `roots`
  std::string failure;      // empty on success, else the solver's flag ("CVODE: CV_TOO_MUCH_WORK")
  [[nodiscard]] bool ok() const { return failure.empty(); }
};

class OdeSolver {
 public:
  // Sets up the integration from (t0, y0); throws if any setup call fails.
  OdeSolver(OdeFunctions functions, double t0, const ConstOdeVector& y0,
            const OdeSolverOptions& options);
  ~OdeSolver();
  OdeSolver(const OdeSolver&) = delete;  // the solver holds a pointer to this object
  OdeSolver& operator=(const OdeSolver&) = delete;

  // Restarts at (t0, y0): after a discontinuity of the right-hand side. The counters restart.
  void reinitialise(double t0, const ConstOdeVector& y0);
  // The solver never steps past t_stop.
  void set_stop_time(double t_stop);
  // Integrates to t_out (or the stop time, or a root), or takes one internal step towards it.
  // Rethrows an exception thrown by a callback.
  OdeAdvance advance(double t_out);
  OdeAdvance step(double t_out);

  [[nodiscard]] Eigen::Map<const Eigen::VectorXd> state() const;
  [[nodiscard]] int size() const { return n_; }
  [[nodiscard]] OdeSolverStats stats() const;  // since the last (re)initialisation
  // After a root_found advance: per root function, +1 or -1 where it crossed zero (the
  // direction of g), 0 where it did not.
  [[nodiscard]] std::vector<int> roots_found() const;

 private:
  struct Handles;
  struct Callbacks;
  void set_up_cvode(double t0);
  void set_up_iteration();
  void set_up_preconditioner();
  void set_up_runge_kutta(double t0);
  OdeAdvance integrate(double t_out, bool one_step);
  void check(int flag, const char* call) const;
  [[nodiscard]] bool is_runge_kutta() const { return options_.method == OdeMethod::kRungeKutta; }

  int n_;
  OdeFunctions functions_;
  OdeSolverOptions options_;
  std::unique_ptr<Handles> h_;
  std::exception_ptr pending_;  // the first exception a callback threw
  std::string last_error_;      // the solver's last error message (for setup failures)
};

}  // namespace hale
