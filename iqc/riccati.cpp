#include "iqc/riccati.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "iqc/gramian.hpp"

namespace hale::iqc {

std::string to_string(RdeStatus status) {
  switch (status) {
    case RdeStatus::kFeasible:
      return "feasible";
    case RdeStatus::kRNotNegativeDefinite:
      return "r_not_negative_definite";
    case RdeStatus::kFiniteEscape:
      return "finite_escape";
    case RdeStatus::kSolverFailure:
      return "solver_failure";
    case RdeStatus::kStepLimit:
      return "step_limit";
  }
  return "unknown";
}

namespace {

std::string at_time(const std::string& what, double t) {
  std::ostringstream s;
  s.precision(6);
  s << what << " at t = " << t << " s";
  return s.str();
}

// The Riccati right-hand side for one (M, gamma). Everything that does not depend on P is
// evaluated at t from the interpolated extended system; for an LTI system once.
class RiccatiOde final : public MatrixOde {
 public:
  RiccatiOde(const LtvSystem& H, const ExtendedSizes& sizes, const Eigen::MatrixXd& M, double gamma,
             Metric metric)
      : H_(H), gamma_(gamma) {
    nc_ = sizes.nz + (metric == Metric::kL2ToL2 ? sizes.ne : 0);
    nw_ = sizes.nw;
    m_ = sizes.nw + sizes.nd;
    Mc_ = Eigen::MatrixXd::Zero(nc_, nc_);
    Mc_.topLeftCorner(sizes.nz, sizes.nz) = M;
    if (metric == Metric::kL2ToL2)
      Mc_.bottomRightCorner(sizes.ne, sizes.ne).diagonal().setConstant(1.0 / gamma);
  }

  // Evaluates the P-independent terms at t; returns false if R is not negative definite.
  bool prepare(double t) {
    // CVODE evaluates the right-hand side several times at one t (Newton iterations).
    if (prepared_ && (H_.is_lti() || t == prepared_t_)) return prepared_ok_;
    prepared_t_ = t;
    H_.at(t, s_);
    const auto Cc = s_.C.topRows(nc_);
    const auto Dc = s_.D.topRows(nc_);
    MC_.noalias() = Mc_ * Cc;
    MD_.noalias() = Mc_ * Dc;
    N_.noalias() = -Dc.transpose() * MD_;
    N_.diagonal().tail(m_ - nw_).array() += gamma_;
    Dm_.noalias() = MD_.transpose() * Cc;
    Q0_.noalias() = Cc.transpose() * MC_;
    llt_.compute(N_);
    prepared_ = true;
    prepared_ok_ = llt_.info() == Eigen::Success;
    return prepared_ok_;
  }

  std::string rhs(double t, const Eigen::MatrixXd& P, Eigen::MatrixXd& F) override {
    if (!prepare(t)) return at_time("R not negative definite", t);
    const auto& A = s_.A;
    const auto& B = s_.B;
    U_ = Dm_;
    U_.noalias() += B.transpose() * P;
    NU_ = llt_.solve(U_);
    AP_.noalias() = A.transpose() * P;
    F = -Q0_;
    F -= AP_;
    F -= AP_.transpose();
    F.noalias() -= U_.transpose() * NU_;
    return {};
  }

  std::string jacobian(double t, const Eigen::MatrixXd& P, Eigen::MatrixXd& K) override {
    if (!prepare(t)) return at_time("R not negative definite", t);
    U_ = Dm_;
    U_.noalias() += s_.B.transpose() * P;
    NU_ = llt_.solve(U_);
    K = -s_.A;
    K.noalias() -= s_.B * NU_;
    return {};
  }

  // -R^-1 U at the last prepared time: [w; d] = -R^-1 U x = N^-1 U x.
  void feedback(const Eigen::MatrixXd& P, Eigen::MatrixXd& Kin) {
    U_ = Dm_;
    U_.noalias() += s_.B.transpose() * P;
    Kin = llt_.solve(U_);
  }

  [[nodiscard]] const Eigen::MatrixXd& q0() const { return Q0_; }

 private:
  const LtvSystem& H_;
  double gamma_;
  int nc_ = 0, nw_ = 0, m_ = 0;
  Eigen::MatrixXd Mc_;
  StateSpaceSample s_;
  Eigen::MatrixXd MC_, MD_, N_, Dm_, Q0_, U_, NU_, AP_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  bool prepared_ = false;
  bool prepared_ok_ = false;
  double prepared_t_ = 0.0;
};

}  // namespace

RdeResult solve_rde(const LtvSystem& H, const ExtendedSizes& sizes, const Eigen::MatrixXd& M,
                    double gamma, Metric metric, const Horizon& horizon,
                    const RdeOptions& options) {
  RdeResult result;
  const auto n = H.nx();
  const double t0 = horizon.t0_s;
  const double tf = horizon.tf_s;
  if (options.ode.linear_solver == LinearSolverKind::kDense && n > kMaxDenseStates) {
    result.status = RdeStatus::kSolverFailure;
    result.time_s = tf;
    result.reason = "the dense linear solver is limited to " + std::to_string(kMaxDenseStates) +
                    " states (" + std::to_string(n) + " here; its Newton matrix has n^4 entries)";
    return result;
  }
  RiccatiOde ode(H, sizes, M, gamma, metric);

  // R < 0 on the horizon: at every grid point inside it, at both ends and at interval midpoints
  // (R is quadratic in t between grid points, and constant for an LTI system).
  std::vector<double> checks = {tf, t0};
  const auto& grid = H.time_s();
  if (!H.is_lti()) {
    for (std::size_t k = 0; k < grid.size(); ++k) {
      if (grid[k] > t0 && grid[k] < tf) checks.push_back(grid[k]);
      if (k + 1 < grid.size()) {
        const double mid = 0.5 * (grid[k] + grid[k + 1]);
        if (mid > t0 && mid < tf) checks.push_back(mid);
      }
    }
  }
  // Scales: with r the reachable sizes of the states (the largest |x_i| a unit disturbance can
  // cause), r_i r_j P_ij is the storage of the states that can occur, in units that do not depend
  // on those of the states. Its performance part, the terminal |e(T)|^2 / gamma (or the running
  // e'e / gamma of the L2 metric), is what the bound is made of: the absolute tolerances are a
  // fraction of it. The multiplier's supply z'Mz can make P far larger (its size follows that of
  // M, not gamma): the escape level is a multiple of the larger of the two.
  const Eigen::VectorXd reach = options.state_scale.size() == n
                                    ? options.state_scale
                                    : reachable_state_scales(H, horizon, options.ode);
  const auto scaled_max = [&](const Eigen::MatrixXd& Q) {
    return (reach.asDiagonal() * Q * reach.asDiagonal()).cwiseAbs().maxCoeff();
  };
  double supply_scale = 0.0, performance_scale = 0.0;
  for (double t : checks) {
    RiccatiOde probe(H, sizes, M, gamma, metric);
    if (!probe.prepare(t)) {
      result.status = RdeStatus::kRNotNegativeDefinite;
      result.time_s = t;
      result.reason = at_time("R not negative definite", t);
      return result;
    }
    supply_scale = std::max(supply_scale, (tf - t0) * scaled_max(probe.q0()));
    if (metric == Metric::kL2ToL2) {
      const StateSpaceSample st = H.at(t);
      const Eigen::MatrixXd Ce = st.C.bottomRows(sizes.ne);
      performance_scale =
          std::max(performance_scale, (tf - t0) * scaled_max(Ce.transpose() * Ce) / gamma);
    }
  }

  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  if (metric == Metric::kL2ToEuclidean) {
    const StateSpaceSample s = H.at(tf);
    const auto Ce = s.C.bottomRows(sizes.ne);
    P.noalias() = Ce.transpose() * Ce / gamma;
  }
  performance_scale =
      std::max({performance_scale, scaled_max(P), std::numeric_limits<double>::min()});
  const Eigen::VectorXd inv_r = reach.cwiseInverse();
  MatrixOdeOptions ode_options = options.ode;
  ode_options.abs_tol_matrix =
      (options.abs_tol_ratio * performance_scale) * inv_r * inv_r.transpose();
  const double escape_level = options.escape_ratio * std::max(performance_scale, supply_scale);
  if (options.keep_trajectory) {
    result.trajectory.t_s.push_back(tf);
    result.trajectory.P.push_back(P);
  }
  // integrate_matrix_ode bounds the whole solve by riccati.max_steps (a stiff or fast-oscillating
  // system could otherwise integrate for hours).
  auto observer = [&](double t, const Eigen::MatrixXd& Pt) {
    if (options.keep_trajectory) {
      result.trajectory.t_s.push_back(t);
      result.trajectory.P.push_back(Pt);
    }
    return Pt.allFinite() && scaled_max(Pt) <= escape_level;
  };
  const MatrixOdeResult r = integrate_matrix_ode(ode, tf, t0, P, ode_options, observer);
  result.stats = r.stats;
  result.time_s = r.t;
  result.P_t0 = P;
  switch (r.outcome) {
    case MatrixOdeOutcome::kReachedEnd: {
      result.status = RdeStatus::kFeasible;
      result.time_s = t0;
      const Eigen::MatrixXd S = 0.5 * (P + P.transpose());
      const double top = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly)
                             .eigenvalues()
                             .maxCoeff();
      if (top > 0.0 && std::isfinite(top)) result.margin = 1.0 / top;
      break;
    }
    case MatrixOdeOutcome::kStepLimit:
      result.status = RdeStatus::kStepLimit;
      result.reason = at_time("step limit of " + std::to_string(options.ode.max_steps) +
                                  " steps (riccati.max_steps) reached",
                              r.t) +
                      " (treated as infeasible; the system needs more steps on this horizon: "
                      "raise riccati.max_steps, or it is too stiff or oscillates too fast)";
      break;
    case MatrixOdeOutcome::kStoppedByObserver:
      result.status = RdeStatus::kFiniteEscape;
      result.reason = at_time("finite escape of the Riccati solution", r.t);
      break;
    case MatrixOdeOutcome::kRhsFailed:
      result.status = r.reason.rfind("R not", 0) == 0 ? RdeStatus::kRNotNegativeDefinite
                                                      : RdeStatus::kSolverFailure;
      result.reason = r.reason;
      break;
    case MatrixOdeOutcome::kSolverFailed:
      result.status = RdeStatus::kSolverFailure;
      result.reason = at_time(r.reason + " (treated as infeasible)", r.t);
      break;
  }
  return result;
}

bool worst_case_gain(const LtvSystem& H, const ExtendedSizes& sizes, const Eigen::MatrixXd& M,
                     double gamma, Metric metric, double t, const Eigen::MatrixXd& P,
                     Eigen::MatrixXd& K_inputs) {
  RiccatiOde ode(H, sizes, M, gamma, metric);
  if (!ode.prepare(t)) return false;
  ode.feedback(P, K_inputs);
  return true;
}

}  // namespace hale::iqc
