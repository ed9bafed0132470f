#include "linearize/ltv_model.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "iqc/matrix_ode.hpp"
#include "sim/cvode_integrator.hpp"

namespace hale::linearize {
namespace {

Eigen::MatrixXd rows_cols(const Eigen::MatrixXd& m, const std::vector<int>& rows,
                          const std::vector<int>& cols) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < cols.size(); ++j)
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = m(rows[i], cols[j]);
  return out;
}

std::vector<int> all(Eigen::Index n) {
  std::vector<int> v(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = static_cast<int>(i);
  return v;
}

sim::IntegratorOptions bdf(const LinearSimulationOptions& o) {
  sim::IntegratorOptions io;
  io.method = sim::IntegrationMethod::kBdf;
  io.relative_tolerance = o.rel_tol;
  io.absolute_tolerance = o.abs_tol;
  io.max_steps_per_call = 200000;
  return io;
}

// W' = A W + W A' + Bu Bu' for the Gramian envelope.
class GramianOde final : public iqc::MatrixOde {
 public:
  GramianOde(const iqc::LtvSystem& sys, std::vector<int> inputs)
      : sys_(sys), inputs_(std::move(inputs)) {}
  std::string rhs(double t, const Eigen::MatrixXd& W, Eigen::MatrixXd& F) override {
    sys_.at(t, s_);
    const Eigen::MatrixXd bu = rows_cols(s_.B, all(s_.B.rows()), inputs_);
    aw_.noalias() = s_.A * W;
    F = aw_ + aw_.transpose();
    F.noalias() += bu * bu.transpose();
    return {};
  }
  std::string jacobian(double t, const Eigen::MatrixXd&, Eigen::MatrixXd& K) override {
    sys_.at(t, s_);
    K = s_.A.transpose();
    return {};
  }

 private:
  const iqc::LtvSystem& sys_;
  std::vector<int> inputs_;
  iqc::StateSpaceSample s_;
  Eigen::MatrixXd aw_;
};

// Rows of C, each times its weight.
Eigen::MatrixXd weighted_rows(const Eigen::MatrixXd& c, const std::vector<int>& rows,
                              const std::vector<double>& weights) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), c.cols());
  for (std::size_t i = 0; i < rows.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = weights[i] * c.row(rows[i]);
  return out;
}

// Q' = -(A'Q + QA + Cr'Cr), integrated from T towards t0: the Lyapunov operator of its
// Jacobian is E -> K'E + EK with K = -A.
class ObservabilityOde final : public iqc::MatrixOde {
 public:
  ObservabilityOde(const iqc::LtvSystem& sys, std::vector<int> outputs, std::vector<double> weights)
      : sys_(sys), outputs_(std::move(outputs)), weights_(std::move(weights)) {}
  std::string rhs(double t, const Eigen::MatrixXd& Q, Eigen::MatrixXd& F) override {
    sys_.at(t, s_);
    const Eigen::MatrixXd cr = weighted_rows(s_.C, outputs_, weights_);
    qa_.noalias() = Q * s_.A;
    F = -(qa_ + qa_.transpose());
    F.noalias() -= cr.transpose() * cr;
    return {};
  }
  std::string jacobian(double t, const Eigen::MatrixXd&, Eigen::MatrixXd& K) override {
    sys_.at(t, s_);
    K = -s_.A;
    return {};
  }

 private:
  const iqc::LtvSystem& sys_;
  std::vector<int> outputs_;
  std::vector<double> weights_;
  iqc::StateSpaceSample s_;
  Eigen::MatrixXd qa_;
};

double top_eigenvalue(const Eigen::MatrixXd& y) {
  if (y.rows() == 1) return y(0, 0);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (y + y.transpose()));
  return es.eigenvalues()(y.rows() - 1);
}

}  // namespace

iqc::LtvSystem to_ltv_system(const LtvModel& model) {
  HALE_DEMAND(!model.models.empty() && model.models.size() == model.time_s.size(),
              "one model per grid time");
  std::vector<iqc::StateSpaceSample> samples;
  for (const auto& m : model.models) samples.push_back({m.a, m.b, m.c, m.d});
  iqc::LtvSystem sys(model.time_s, std::move(samples));
  sys.state_names = model.models.front().state_names;
  sys.input_names = model.models.front().input_names;
  sys.output_names = model.models.front().output_names;
  return sys;
}

LinearResponse simulate_linear(const iqc::LtvSystem& system,
                               const std::function<Eigen::VectorXd(double)>& input,
                               const std::vector<double>& times,
                               const LinearSimulationOptions& options) {
  LinearResponse r;
  const int n = system.nx();
  r.time_s = times;
  r.outputs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(times.size()), system.ny());
  r.states = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(times.size()), n);
  iqc::StateSpaceSample s;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const auto record = [&](std::size_t k) {
    system.at(times[k], s);
    const Eigen::VectorXd u = input(times[k]);
    r.outputs.row(static_cast<Eigen::Index>(k)) = (s.C * x + s.D * u).transpose();
    r.states.row(static_cast<Eigen::Index>(k)) = x.transpose();
  };
  if (times.empty()) return r;
  if (n == 0) {
    for (std::size_t k = 0; k < times.size(); ++k) record(k);
    return r;
  }
  iqc::StateSpaceSample sr;
  sim::CvodeIntegrator integ(
      n,
      [&](double t, const Eigen::Ref<const Eigen::VectorXd>& xs, Eigen::Ref<Eigen::VectorXd> xd) {
        system.at(t, sr);
        xd.noalias() = sr.A * xs;
        xd.noalias() += sr.B * input(t);
        return 0;
      },
      bdf(options));
  record(0);
  std::vector<double> stops(times.begin(), times.end());
  for (double b : options.breakpoints)
    if (b > times.front() && b < times.back()) stops.push_back(b);
  std::sort(stops.begin(), stops.end());
  std::size_t next = 1;
  integ.reinitialise(times.front(), x);
  for (std::size_t i = 1; i < stops.size(); ++i) {
    if (stops[i] <= stops[i - 1]) continue;
    double reached = stops[i - 1];
    const std::string err = integ.advance(stops[i], x, reached);
    if (!err.empty()) {
      r.ok = false;
      r.reason = err + " at t = " + std::to_string(reached) + " s";
      return r;
    }
    while (next < times.size() && times[next] <= stops[i] + 1e-12) record(next++);
    for (double b : options.breakpoints)
      if (std::abs(b - stops[i]) < 1e-12) integ.reinitialise(stops[i], x);
  }
  return r;
}

GainResult final_time_gain(const iqc::LtvSystem& system, const std::vector<int>& inputs,
                           const std::vector<int>& outputs, double t0_s, double tf_s,
                           const LinearSimulationOptions& options) {
  GainResult g;
  const int n = system.nx();
  const int m = static_cast<int>(outputs.size());
  HALE_DEMAND(tf_s > t0_s && m > 0, "a horizon and at least one output");
  const iqc::StateSpaceSample sT = system.at(tf_s);
  const Eigen::MatrixXd cy = rows_cols(sT.C, outputs, all(n));
  const Eigen::MatrixXd dy = rows_cols(sT.D, outputs, inputs);
  if (dy.size() > 0 && dy.cwiseAbs().maxCoeff() > 0.0) {
    g.ok = false;
    g.reason = "the output has feedthrough from the input at T";
    return g;
  }
  // tau = T - t: Y_tau = A(T - tau)' Y, Q_tau = (Bu' Y)' (Bu' Y); state [vec Y; vec Q].
  const int ny = n * m;
  Eigen::VectorXd x(ny + m * m);
  x.head(ny) = Eigen::Map<const Eigen::VectorXd>(Eigen::MatrixXd(cy.transpose()).data(), ny);
  x.tail(m * m).setZero();
  iqc::StateSpaceSample s;
  sim::IntegratorOptions io = bdf(options);
  io.absolute_tolerance = options.abs_tol * std::max(1.0, cy.cwiseAbs().maxCoeff());
  sim::CvodeIntegrator integ(
      ny + m * m,
      [&](double tau, const Eigen::Ref<const Eigen::VectorXd>& xs, Eigen::Ref<Eigen::VectorXd> xd) {
        system.at(tf_s - tau, s);
        const Eigen::Map<const Eigen::MatrixXd> y(xs.data(), n, m);
        Eigen::Map<Eigen::MatrixXd> ydot(xd.data(), n, m);
        ydot.noalias() = s.A.transpose() * y;
        const Eigen::MatrixXd bu = rows_cols(s.B, all(n), inputs);
        const Eigen::MatrixXd by = bu.transpose() * y;
        Eigen::Map<Eigen::MatrixXd>(xd.data() + ny, m, m) = by.transpose() * by;
        return 0;
      },
      io);
  // Restart at the grid points inside the horizon, where dA/dt jumps.
  std::vector<double> stops;
  for (double t : system.time_s())
    if (t > t0_s + 1e-12 && t < tf_s - 1e-12) stops.push_back(tf_s - t);
  std::sort(stops.begin(), stops.end());
  stops.push_back(tf_s - t0_s);
  double tau = 0.0;
  for (double stop : stops) {
    integ.reinitialise(tau, x);
    double reached = tau;
    const std::string err = integ.advance(stop, x, reached);
    if (!err.empty()) {
      g.ok = false;
      g.reason = "adjoint integration: " + err;
      return g;
    }
    tau = stop;
  }
  const Eigen::Map<const Eigen::MatrixXd> q(x.data() + ny, m, m);
  g.gain = std::sqrt(std::max(top_eigenvalue(q), 0.0));
  return g;
}

GainEnvelope gain_envelope(const iqc::LtvSystem& system, const std::vector<int>& inputs,
                           const std::vector<int>& outputs, double t0_s, double tf_s,
                           double rel_tol) {
  GainEnvelope env;
  const int n = system.nx();
  GramianOde ode(system, inputs);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
  iqc::MatrixOdeOptions opt;
  opt.rel_tol = rel_tol;
  const iqc::StateSpaceSample s0 = system.at(t0_s);
  const double scale = std::max(rows_cols(s0.B, all(n), inputs).squaredNorm(), 1e-300);
  opt.abs_tol = rel_tol * 1e-3 * scale * (tf_s - t0_s);
  iqc::StateSpaceSample s;
  const auto value = [&](double t, const Eigen::MatrixXd& P) {
    system.at(t, s);
    const Eigen::MatrixXd cy = rows_cols(s.C, outputs, all(n));
    return std::sqrt(std::max(top_eigenvalue(cy * P * cy.transpose()), 0.0));
  };
  env.gramian_integral = Eigen::MatrixXd::Zero(n, n);
  double last_t = t0_s;
  Eigen::MatrixXd last_w = W;
  const auto observer = [&](double t, const Eigen::MatrixXd& P) {
    env.gramian_integral += 0.5 * (t - last_t) * (P + last_w);
    last_t = t;
    last_w = P;
    const double v = value(t, P);
    if (v > env.max_gain) {
      env.max_gain = v;
      env.max_gain_time_s = t;
    }
    return true;
  };
  const auto r = iqc::integrate_matrix_ode(ode, t0_s, tf_s, W, opt, observer);
  if (r.outcome != iqc::MatrixOdeOutcome::kReachedEnd) {
    env.ok = false;
    env.reason = "Gramian integration stopped at t = " + std::to_string(r.t) + " s: " + r.reason;
    return env;
  }
  env.final_gain = value(tf_s, W);
  if (env.final_gain > env.max_gain) {
    env.max_gain = env.final_gain;
    env.max_gain_time_s = tf_s;
  }
  return env;
}

ObservabilityIntegral observability_integral(const iqc::LtvSystem& system,
                                             const std::vector<int>& final_outputs,
                                             const std::vector<double>& final_weights,
                                             const std::vector<int>& running_outputs,
                                             const std::vector<double>& running_weights,
                                             double t0_s, double tf_s, double rel_tol) {
  HALE_DEMAND(final_outputs.size() == final_weights.size() &&
                  running_outputs.size() == running_weights.size() && tf_s > t0_s,
              "a weight for every output and a horizon");
  ObservabilityIntegral out;
  const int n = system.nx();
  const Eigen::MatrixXd cf = weighted_rows(system.at(tf_s).C, final_outputs, final_weights);
  Eigen::MatrixXd Q = cf.transpose() * cf;
  ObservabilityOde ode(system, running_outputs, running_weights);
  iqc::MatrixOdeOptions opt;
  opt.rel_tol = rel_tol;
  // The scale of Q: its final value, or what the running outputs add over the horizon.
  double scale = cf.squaredNorm();
  if (!running_outputs.empty())
    scale = std::max(
        scale, weighted_rows(system.at(tf_s).C, running_outputs, running_weights).squaredNorm() *
                   (tf_s - t0_s));
  opt.abs_tol = rel_tol * 1e-3 * std::max(scale, 1e-300) * (tf_s - t0_s);
  out.gramian_integral = Eigen::MatrixXd::Zero(n, n);
  double last_t = tf_s;
  Eigen::MatrixXd last_q = Q;
  const auto observer = [&](double t, const Eigen::MatrixXd& P) {
    out.gramian_integral += 0.5 * (last_t - t) * (P + last_q);
    last_t = t;
    last_q = P;
    return true;
  };
  const auto r = iqc::integrate_matrix_ode(ode, tf_s, t0_s, Q, opt, observer);
  if (r.outcome != iqc::MatrixOdeOutcome::kReachedEnd) {
    out.ok = false;
    out.reason = "observability Gramian integration stopped at t = " + std::to_string(r.t) +
                 " s: " + r.reason;
  }
  return out;
}

}  // namespace hale::linearize
