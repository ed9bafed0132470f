#pragma once
// Theorem 1 of the reference paper for a fixed IQC matrix M and gain gamma: the check R(t) < 0
// and the Riccati differential equation integrated backward from P(T), with finite-escape
// detection. gamma is the gain itself (|e(T)| <= gamma ||d||, P(T) = C2(T)'C2(T)/gamma).
//
// The extended system H (plant plus IQC filter, Eq. 3) has inputs [w; d] (nw + nd) and outputs
// [z; e] (nz + ne). The dissipation inequality with storage x'P(t)x is
//   d/dt(x'Px) + z'Mz + s(e) - gamma |d|^2 <= 0,
// with s(e) = 0 and P(T) = C2'C2/gamma for the L2-to-Euclidean gain at T (Eq. 4), and
// s(e) = e'e/gamma, P(T) = 0 for the L2-to-L2 gain ||e|| <= gamma ||d|| (see docs/iqc.md).
// Writing Cc, Dc, Mc for the quadratic output ([z] or [z; e]) and its weight (M or
// diag(M,I/gamma)):
//   R = Dc'Mc Dc - gamma diag(0, I_nd) < 0,   U = B'P + Dc'Mc Cc,
//   -P' = A'P + PA + Cc'Mc Cc - U' R^-1 U,
// which is Eqs. (7)-(10) expanded.
#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

#include "iqc/ltv_system.hpp"
#include "iqc/matrix_ode.hpp"

namespace hale::iqc {

enum class Metric { kL2ToEuclidean, kL2ToL2 };

struct Horizon {
  double t0_s = 0.0;
  double tf_s = 0.0;
};

// Input and output partition of the extended system.
struct ExtendedSizes {
  int nw = 0;  // uncertainty outputs entering H
  int nd = 0;  // disturbances
  int nz = 0;  // IQC filter outputs
  int ne = 0;  // performance outputs
};

// kStepLimit: the solve reached RdeOptions::ode.max_steps, which decides nothing about gamma (it
// counts as infeasible, so a bound stays guaranteed) and says that any gamma needs as many steps.
enum class RdeStatus {
  kFeasible,
  kRNotNegativeDefinite,
  kFiniteEscape,
  kSolverFailure,
  kStepLimit
};

std::string to_string(RdeStatus status);

// The dense linear solver (LinearSolverKind::kDense) factors the n^2-by-n^2 Newton matrix: at most
// this many states (50: 6.25 million entries, 50 MB); beyond it a solve fails with the reason.
inline constexpr long kMaxDenseStates = 50;

struct RdeOptions {
  // ode.max_steps bounds the steps of the whole solve (exceeded: kStepLimit with the reason).
  MatrixOdeOptions ode;
  // P is measured in the scaled form r_i r_j P_ij, with r the reachable sizes of the states
  // (gramian.hpp, reachable_state_scales), against two scales that do not depend on the units of
  // the states: the performance scale s_e, the largest scaled entry of P(T) = C2'C2 / gamma (L2
  // metric: of (T - t0) Ce'Ce / gamma), and the supply scale s_z, that of (T - t0) Cc'Mc Cc,
  // which follows the size of the multiplier (docs/iqc.md, Scaling).
  // Finite escape: a scaled entry above escape_ratio * max(s_e, s_z). Declaring escape early
  // only makes the bound conservative.
  double escape_ratio = 1e10;
  // Absolute tolerance of each entry of P: abs_tol_ratio * s_e / (r_i r_j).
  double abs_tol_ratio = 1e-8;
  Eigen::VectorXd state_scale;  // r; empty: computed by solve_rde (one Gramian integration)
  bool keep_trajectory = false;
};

// P at the solver's internal steps, from T backward.
struct RdeTrajectory {
  std::vector<double> t_s;
  std::vector<Eigen::MatrixXd> P;
};

struct RdeResult {
  RdeStatus status = RdeStatus::kFeasible;
  double time_s = 0.0;  // where it failed (escape, R check), or t0 when feasible
  std::string reason;
  MatrixOdeStats stats;
  Eigen::MatrixXd P_t0;  // P at t0 (feasible) or at the last time reached
  // Distance to the conjugate point, 1 / lambda_max(P(t0)) when feasible and P(t0) has a
  // positive eigenvalue (NaN otherwise): it vanishes like (gamma - gamma*) near the smallest
  // feasible gamma (see bisection.hpp).
  double margin = std::numeric_limits<double>::quiet_NaN();
  RdeTrajectory trajectory;
  [[nodiscard]] bool feasible() const { return status == RdeStatus::kFeasible; }
};

// Solves the RDE for M (nz x nz, symmetric) and gamma on the horizon. H must cover the horizon
// (checked by the caller when the problem is loaded).
RdeResult solve_rde(const LtvSystem& H, const ExtendedSizes& sizes, const Eigen::MatrixXd& M,
                    double gamma, Metric metric, const Horizon& horizon, const RdeOptions& options);

// The worst-case feedback of the RDE at (t, P): [w; d] = -R^-1 U x (the maximising inputs).
// Returns false if R is not negative definite at t.
bool worst_case_gain(const LtvSystem& H, const ExtendedSizes& sizes, const Eigen::MatrixXd& M,
                     double gamma, Metric metric, double t, const Eigen::MatrixXd& P,
                     Eigen::MatrixXd& K_inputs);

}  // namespace hale::iqc
