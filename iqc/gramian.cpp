#include "iqc/gramian.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

#include "iqc/bisection.hpp"
#include "iqc/vector_ode.hpp"

namespace hale::iqc {
namespace {

class LyapunovOde final : public MatrixOde {
 public:
  LyapunovOde(const LtvSystem& G, const ChannelSelection& ch) : G_(G), ch_(ch) {}
  std::string rhs(double t, const Eigen::MatrixXd& W, Eigen::MatrixXd& F) override {
    G_.at(t, s_);
    const auto Bd = s_.B.middleCols(ch_.input_first, ch_.input_count);
    AW_.noalias() = s_.A * W;
    F = AW_ + AW_.transpose();
    F.noalias() += Bd * Bd.transpose();
    return {};
  }
  std::string jacobian(double t, const Eigen::MatrixXd&, Eigen::MatrixXd& K) override {
    G_.at(t, s_);
    K = s_.A.transpose();
    return {};
  }

 private:
  const LtvSystem& G_;
  ChannelSelection ch_;
  StateSpaceSample s_;
  Eigen::MatrixXd AW_;
};

// W' = AW + WA' + Bd Bd' from W(t0) = 0; without per-entry tolerances, one absolute tolerance
// for every entry from the size of the input (W grows like Bd Bd' times the horizon). The
// largest diagonal over the steps is collected in `largest`.
MatrixOdeResult integrate_gramian(const LtvSystem& G, const ChannelSelection& channels,
                                  const Horizon& horizon, const MatrixOdeOptions& options,
                                  Eigen::MatrixXd& W, Eigen::VectorXd& largest) {
  LyapunovOde ode(G, channels);
  W = Eigen::MatrixXd::Zero(G.nx(), G.nx());
  MatrixOdeOptions opt = options;
  if (opt.abs_tol_matrix.size() == 0) {
    const StateSpaceSample s0 = G.at(horizon.t0_s);
    const double scale =
        std::max(s0.B.middleCols(channels.input_first, channels.input_count).squaredNorm(), 1e-300);
    opt.abs_tol = options.rel_tol * 1e-3 * scale * (horizon.tf_s - horizon.t0_s);
  }
  largest = Eigen::VectorXd::Zero(G.nx());
  return integrate_matrix_ode(ode, horizon.t0_s, horizon.tf_s, W, opt,
                              [&](double, const Eigen::MatrixXd& Wt) {
                                largest = largest.cwiseMax(Wt.diagonal());
                                return true;
                              });
}

// sqrt of the largest diagonal, floored at 1e-6 of its maximum (ones if nothing is reached).
Eigen::VectorXd state_sizes(const Eigen::VectorXd& largest_diagonal) {
  Eigen::VectorXd r = largest_diagonal.cwiseMax(0.0).cwiseSqrt();
  const double top = r.allFinite() ? r.maxCoeff() : 0.0;
  if (!(top > 0.0)) return Eigen::VectorXd::Ones(r.size());
  return r.cwiseMax(1e-6 * top);
}

}  // namespace

GramianResult controllability_gramian(const LtvSystem& G, const ChannelSelection& channels,
                                      const Horizon& horizon, const MatrixOdeOptions& options) {
  // Two passes: the first, with one absolute tolerance, gives the size r_i each state reaches;
  // the second resolves every entry to 1e-3 rel_tol of r_i r_j, so that states of very
  // different units are integrated alike (the gain is then the same in any state coordinates).
  GramianResult out;
  Eigen::VectorXd largest;
  MatrixOdeOptions opt = options;
  opt.abs_tol_matrix.resize(0, 0);
  MatrixOdeResult r = integrate_gramian(G, channels, horizon, opt, out.W, largest);
  if (r.outcome == MatrixOdeOutcome::kReachedEnd) {
    const Eigen::VectorXd sizes = state_sizes(largest);
    opt.abs_tol_matrix = (options.rel_tol * 1e-3) * sizes * sizes.transpose();
    const MatrixOdeStats first = r.stats;
    r = integrate_gramian(G, channels, horizon, opt, out.W, largest);
    accumulate(r.stats, first);
  }
  out.stats = r.stats;
  out.ok = r.outcome == MatrixOdeOutcome::kReachedEnd;
  out.reason = r.reason;
  out.W = (0.5 * (out.W + out.W.transpose())).eval();
  return out;
}

Eigen::VectorXd reachable_state_scales(const LtvSystem& G, const Horizon& horizon,
                                       const MatrixOdeOptions& options) {
  Eigen::MatrixXd W;
  Eigen::VectorXd largest;
  MatrixOdeOptions opt = options;
  opt.abs_tol_matrix.resize(0, 0);
  // Sizes for the tolerances only: after a failed integration (step limit) the sizes reached so
  // far serve, and the analysis that uses them meets the same limit and reports it.
  (void)integrate_gramian(G, {0, static_cast<int>(G.nu()), 0, 0}, horizon, opt, W, largest);
  return state_sizes(largest);
}

NominalGain nominal_gain_euclidean(const LtvSystem& G, const ChannelSelection& channels,
                                   const Horizon& horizon, const MatrixOdeOptions& options) {
  NominalGain out;
  out.gramian = controllability_gramian(G, channels, horizon, options);
  const StateSpaceSample sT = G.at(horizon.tf_s);
  const auto Ce = sT.C.middleRows(channels.output_first, channels.output_count);
  const Eigen::MatrixXd Y = Ce * out.gramian.W * Ce.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Y);
  const Eigen::Index top = Y.rows() - 1;
  out.gamma = std::sqrt(std::max(eig.eigenvalues()(top), 0.0));
  out.direction = eig.eigenvectors().col(top);
  return out;
}

Signal nominal_worst_case(const LtvSystem& G, const ChannelSelection& ch, const Horizon& horizon,
                          const Eigen::VectorXd& direction, int samples, double rel_tol) {
  const auto n = G.nx();
  // Adjoint backward from T with the running energy q' = -|Bd' lambda|^2 appended.
  VectorOdeFunctions f;
  StateSpaceSample s;
  f.rhs = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) {
    G.at(t, s);
    const auto lam = x.head(n);
    xdot.resize(n + 1);
    xdot.head(n).noalias() = -s.A.transpose() * lam;
    const Eigen::VectorXd d = s.B.middleCols(ch.input_first, ch.input_count).transpose() * lam;
    xdot(n) = -d.squaredNorm();
  };
  f.jacobian = [&](double t, const Eigen::VectorXd& x, Eigen::MatrixXd& J) {
    G.at(t, s);
    const auto Bd = s.B.middleCols(ch.input_first, ch.input_count);
    J = Eigen::MatrixXd::Zero(n + 1, n + 1);
    J.topLeftCorner(n, n) = -s.A.transpose();
    J.block(n, 0, 1, n) = -2.0 * (Bd * (Bd.transpose() * x.head(n))).transpose();
  };
  const StateSpaceSample sT = G.at(horizon.tf_s);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n + 1);
  x0.head(n) = sT.C.middleRows(ch.output_first, ch.output_count).transpose() * direction;
  std::vector<double> times(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i)
    times[static_cast<std::size_t>(samples - 1 - i)] =
        horizon.t0_s + (horizon.tf_s - horizon.t0_s) * i / (samples - 1);
  const double scale = std::max(x0.head(n).cwiseAbs().maxCoeff(), 1e-300);
  const auto r = integrate_vector_ode(f, x0, times, rel_tol, rel_tol * 1e-4 * scale);
  Signal sig;
  sig.times_s.assign(times.rbegin(), times.rend());
  sig.values.resize(samples, ch.input_count);
  const double energy = r.ok ? r.states.back()(n) : 0.0;  // integrated from T down to t0
  sig.l2_norm = std::sqrt(std::max(energy, 0.0));
  const double norm = sig.l2_norm > 0.0 ? sig.l2_norm : 1.0;
  for (int i = 0; i < samples && r.ok; ++i) {
    const double t = sig.times_s[static_cast<std::size_t>(i)];
    G.at(t, s);
    const auto& st = r.states[static_cast<std::size_t>(samples - 1 - i)];
    sig.values.row(i) =
        (s.B.middleCols(ch.input_first, ch.input_count).transpose() * st.head(n)).transpose() /
        norm;
  }
  sig.l2_norm = r.ok ? 1.0 : 0.0;
  return sig;
}

}  // namespace hale::iqc
