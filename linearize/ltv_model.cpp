#include "linearize/ltv_model.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <iterator>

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

namespace {

// The output Gramian C W C' of one selection of a system's outputs (rows) and states (the first
// `states` columns: the whole system, or the full model inside an error system).
struct OutputReader {
  std::vector<int> rows;
  int states = 0;
  [[nodiscard]] Eigen::MatrixXd value(const iqc::StateSpaceSample& s,
                                      const Eigen::MatrixXd& W) const {
    const Eigen::MatrixXd cy = rows_cols(s.C, rows, all(states));
    return cy * W.topLeftCorner(states, states) * cy.transpose();
  }
};

void record(GainEnvelope& env, double t, const Eigen::MatrixXd& y) {
  env.history_t.push_back(t);
  env.history.push_back(y);
  const double v = std::sqrt(std::max(top_eigenvalue(y), 0.0));
  if (v > env.max_gain) {
    env.max_gain = v;
    env.max_gain_time_s = t;
  }
}

// W' = A W + W A' + B_u B_u' from W(t0) = 0, the envelope of each reader's outputs (the Gramian
// integral is the reader's block of W's).
std::vector<GainEnvelope> integrate_envelopes(const iqc::LtvSystem& system,
                                              const std::vector<int>& inputs,
                                              const std::vector<OutputReader>& readers, double t0_s,
                                              double tf_s, double rel_tol) {
  const int n = system.nx();
  std::vector<GainEnvelope> envs(readers.size());
  GramianOde ode(system, inputs);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
  iqc::MatrixOdeOptions opt;
  opt.rel_tol = rel_tol;
  iqc::StateSpaceSample s = system.at(t0_s);
  const double scale = std::max(rows_cols(s.B, all(n), inputs).squaredNorm(), 1e-300);
  opt.abs_tol = rel_tol * 1e-3 * scale * (tf_s - t0_s);
  Eigen::MatrixXd integral = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t k = 0; k < readers.size(); ++k) record(envs[k], t0_s, readers[k].value(s, W));
  double last_t = t0_s;
  Eigen::MatrixXd last_w = W;
  const auto observer = [&](double t, const Eigen::MatrixXd& P) {
    integral += 0.5 * (t - last_t) * (P + last_w);
    last_t = t;
    last_w = P;
    system.at(t, s);
    for (std::size_t k = 0; k < readers.size(); ++k) record(envs[k], t, readers[k].value(s, P));
    return true;
  };
  const auto r = iqc::integrate_matrix_ode(ode, t0_s, tf_s, W, opt, observer);
  for (std::size_t k = 0; k < readers.size(); ++k) {
    GainEnvelope& env = envs[k];
    if (r.outcome != iqc::MatrixOdeOutcome::kReachedEnd) {
      env.ok = false;
      env.reason = "Gramian integration stopped at t = " + std::to_string(r.t) + " s: " + r.reason;
      continue;
    }
    system.at(tf_s, s);
    const Eigen::MatrixXd y = readers[k].value(s, W);
    if (env.history_t.back() != tf_s) record(env, tf_s, y);
    env.final_gain = std::sqrt(std::max(top_eigenvalue(y), 0.0));
    const int m = readers[k].states;
    env.gramian_integral = integral.topLeftCorner(m, m);
  }
  return envs;
}

// C W C' of an envelope's history at t inside its horizon, linear between its samples.
Eigen::MatrixXd history_at(const GainEnvelope& e, double t) {
  const std::vector<double>& ts = e.history_t;
  const auto it = std::lower_bound(ts.begin(), ts.end(), t);
  if (it == ts.begin()) return e.history.front();
  if (it == ts.end()) return e.history.back();
  const auto k = static_cast<std::size_t>(it - ts.begin());
  const double f = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
  return (1.0 - f) * e.history[k - 1] + f * e.history[k];
}

}  // namespace

GainEnvelope gain_envelope(const iqc::LtvSystem& system, const std::vector<int>& inputs,
                           const std::vector<int>& outputs, double t0_s, double tf_s,
                           double rel_tol) {
  return integrate_envelopes(system, inputs, {OutputReader{outputs, system.nx()}}, t0_s, tf_s,
                             rel_tol)
      .front();
}

ErrorEnvelopes error_envelopes(const iqc::LtvSystem& error_system, int full_states,
                               const std::vector<int>& inputs, const std::vector<int>& outputs,
                               double t0_s, double tf_s, double rel_tol) {
  HALE_DEMAND(full_states > 0 && full_states <= error_system.nx(), "the full model's states");
  const std::vector<GainEnvelope> e = integrate_envelopes(
      error_system, inputs,
      {OutputReader{outputs, full_states}, OutputReader{outputs, error_system.nx()}}, t0_s, tf_s,
      rel_tol);
  return {e[0], e[1]};
}

GainEnvelope envelope_of_both(const GainEnvelope& a, const GainEnvelope& b) {
  GainEnvelope out;
  if (!a.ok || !b.ok) {
    out.ok = false;
    out.reason = !a.ok ? a.reason : b.reason;
    return out;
  }
  HALE_DEMAND(!a.history_t.empty() && !b.history_t.empty() &&
                  a.history_t.front() == b.history_t.front() &&
                  a.history_t.back() == b.history_t.back(),
              "two envelopes over the same horizon");
  std::vector<double> times;
  std::merge(a.history_t.begin(), a.history_t.end(), b.history_t.begin(), b.history_t.end(),
             std::back_inserter(times));
  times.erase(std::unique(times.begin(), times.end()), times.end());
  for (double t : times) record(out, t, history_at(a, t) + history_at(b, t));
  const Eigen::MatrixXd final = a.history.back() + b.history.back();
  out.final_gain = std::sqrt(std::max(top_eigenvalue(final), 0.0));
  out.gramian_integral = a.gramian_integral + b.gramian_integral;
  return out;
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
