#pragma once
// Shared fixtures of the linearisation tests: the shipped aircraft and laws, a trim point, and
// nonlinear reference responses integrated directly from the simulator's right-hand side.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "fcs/continuous_law.hpp"
#include "fcs/control_laws.hpp"
#include "linearize/plant_jacobian.hpp"
#include "models/aircraft.hpp"
#include "sim/cvode_integrator.hpp"
#include "sim/dynamics.hpp"
#include "sim/simulation.hpp"
#include "sim/trim.hpp"

namespace hale::linearize::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(HALE_SOURCE_DIR) + "/" + relative;
}

inline std::shared_ptr<const models::Aircraft> shipped_aircraft() {
  static const auto aircraft = models::load_aircraft(source_path("data/hale/aircraft.yaml"));
  return aircraft;
}

// The shipped aircraft with the unsteady strip aerodynamics (aerodynamics.unsteady: true).
inline std::shared_ptr<const models::Aircraft> shipped_unsteady_aircraft() {
  static const auto aircraft = models::load_aircraft(source_path("data/hale/aircraft.yaml"),
                                                     {{"aerodynamics.unsteady", "true"}});
  return aircraft;
}

inline const fcs::ControlLaws& shipped_laws() {
  static const fcs::ControlLaws laws =
      fcs::load_control_laws_file(source_path("data/hale/fcs.yaml"));
  return laws;
}

// Free-flight trim of the shipped aircraft (out of ground effect unless asked).
inline OperatingPoint trim_point(const sim::Dynamics& d, double veas_mps = 10.0,
                                 double altitude_m = 100.0) {
  const sim::TrimResult t = sim::trim(d, {veas_mps, altitude_m, 0.0});
  if (!t.converged) throw std::runtime_error("trim failed: " + t.reason);
  OperatingPoint op;
  op.state = t.state;
  op.inputs = t.inputs;
  op.increments = t.increments;
  return op;
}

// Relative L2 error of a sampled signal against a reference: ||y - r|| / ||r||.
inline double relative_l2(const Eigen::VectorXd& y, const Eigen::VectorXd& r) {
  return (y - r).norm() / r.norm();
}

// 1 - cos pulse of unit peak on [t0, t0 + duration].
inline double one_minus_cos(double t, double t0, double duration) {
  if (t < t0 || t > t0 + duration) return 0.0;
  return 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * (t - t0) / duration));
}

// Doublet of unit amplitude: +1 on [t0, t0 + half), -1 on [t0 + half, t0 + 2 half).
inline double doublet(double t, double t0, double half) {
  if (t < t0 || t >= t0 + 2.0 * half) return 0.0;
  return t < t0 + half ? 1.0 : -1.0;
}

// Integrates x' = f(t, x) by CVODE (Adams, tight tolerances) through `times`, restarting at the
// breakpoints (where an input jumps); calls record(k, x) at every time.
inline void integrate_through(
    int n, const sim::RightHandSide& rhs, Eigen::VectorXd x, const std::vector<double>& times,
    const std::vector<double>& breakpoints,
    const std::function<void(std::size_t, const Eigen::VectorXd&)>& record) {
  sim::IntegratorOptions io;
  io.method = sim::IntegrationMethod::kAdams;
  io.relative_tolerance = 1e-10;
  io.absolute_tolerance = 1e-12;
  io.max_steps_per_call = 200000;
  sim::CvodeIntegrator integ(n, rhs, io);
  std::vector<double> stops(times.begin(), times.end());
  for (double b : breakpoints)
    if (b > times.front() && b < times.back()) stops.push_back(b);
  std::sort(stops.begin(), stops.end());
  stops.erase(std::unique(stops.begin(), stops.end(),
                          [](double a, double b) { return std::abs(a - b) < 1e-12; }),
              stops.end());
  std::size_t next_record = 0;
  record(next_record++, x);
  integ.reinitialise(stops.front(), x);
  for (std::size_t s = 1; s < stops.size(); ++s) {
    double reached = 0.0;
    const std::string err = integ.advance(stops[s], x, reached);
    if (!err.empty()) throw std::runtime_error("nonlinear reference: " + err);
    if (next_record < times.size() && std::abs(stops[s] - times[next_record]) < 1e-12)
      record(next_record++, x);
    for (double b : breakpoints)
      if (std::abs(b - stops[s]) < 1e-12) integ.reinitialise(stops[s], x);
  }
}

// The nonlinear plant from the operating point, with commands u(t) and a uniform wind (NED)
// w(t); the plant outputs (plant_outputs) at every time as rows.
inline Eigen::MatrixXd nonlinear_open_loop(
    const sim::Dynamics& d, const OperatingPoint& op,
    const std::function<sim::ControlInputs(double)>& commands,
    const std::function<Eigen::Vector3d(double)>& wind, const std::vector<double>& times,
    const std::vector<double>& breakpoints) {
  sim::DynamicsContext ctx = d.make_context();
  ctx.increments = op.increments;
  ctx.wind.enabled = false;
  Eigen::MatrixXd out(static_cast<Eigen::Index>(times.size()), plant_output::kCount);
  integrate_through(
      d.layout().size(),
      [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xd) {
        ctx.wind.uniform_e = wind(t);
        d.derivative(t, x, commands(t), ctx, xd);
        return xd.allFinite() ? 0 : 1;
      },
      op.state, times, breakpoints,
      [&](std::size_t k, const Eigen::VectorXd& x) {
        ctx.wind.uniform_e = wind(times[k]);
        Eigen::VectorXd y(plant_output::kCount);
        plant_outputs(d, times[k], x, ctx, y);
        out.row(static_cast<Eigen::Index>(k)) = y.transpose();
      });
  return out;
}

// The nonlinear counterpart of the linear closed loop (ElevatorLoop::kClosed) along a nominal
// run: the nonlinear plant flies the recorded commands (zero-order hold) plus the continuous
// law's deviation command; the law reads the Pade-delayed deviation of the sensed signals from
// those of an unperturbed copy of the plant integrated alongside (the nominal replay). The law's
// inputs are wired by name ("sensed_<channel>" to the law input "<channel>"), independently of
// the library's wiring. Returns the deviation of every plant output at `times` (rows).
inline Eigen::MatrixXd nonlinear_loop_deviation(
    const sim::Dynamics& d, const sim::SimulationResult& nominal, const fcs::ContinuousLaw& law,
    const StateSpace& delays, const std::function<double(double)>& elevator_rad,
    const std::function<Eigen::Vector3d(double)>& wind_e, const std::vector<double>& times,
    std::vector<double> breakpoints) {
  const int n = d.layout().size();
  const int nk = static_cast<int>(law.a.rows());
  const int np = delays.nx();
  const auto& ts = nominal.state_times_s;
  const std::size_t first = static_cast<std::size_t>(
      std::lower_bound(ts.begin(), ts.end(), times.front() - 1e-9) - ts.begin());
  for (std::size_t k = first; k < ts.size(); ++k) breakpoints.push_back(ts[k]);
  // Law input j reads delay output i when the names agree after the "measured_" prefix.
  std::vector<int> law_from_delay(law.input_names.size(), -1);
  for (std::size_t j = 0; j < law.input_names.size(); ++j)
    for (std::size_t i = 0; i < delays.output_names.size(); ++i)
      if (delays.output_names[i] == "measured_" + law.input_names[j])
        law_from_delay[j] = static_cast<int>(i);
  sim::DynamicsContext ctx_nom = d.make_context(), ctx = d.make_context();
  ctx_nom.increments = ctx.increments = nominal.trim.increments;
  ctx_nom.wind.enabled = ctx.wind.enabled = false;
  const auto held = [&](double t) {
    const auto it = std::upper_bound(ts.begin(), ts.end(), t + 1e-9);
    return nominal
        .inputs[static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - ts.begin() - 1))];
  };
  Eigen::VectorXd y_nom(plant_output::kCount), y(plant_output::kCount), v(law.b.cols());
  const auto deviation = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& s) {
    ctx.wind.uniform_e = wind_e(t);
    plant_outputs(d, t, s.head(n), ctx_nom, y_nom);
    plant_outputs(d, t, s.segment(n, n), ctx, y);
    return Eigen::VectorXd(y - y_nom);
  };
  const auto law_input = [&](const Eigen::VectorXd& dy,
                             const Eigen::Ref<const Eigen::VectorXd>& xp) {
    const Eigen::VectorXd sensed = dy.head(np);
    const Eigen::VectorXd measured = delays.c * xp + delays.d * sensed;
    v.setZero();
    for (std::size_t j = 0; j < law_from_delay.size(); ++j)
      if (law_from_delay[j] >= 0) v(static_cast<Eigen::Index>(j)) = measured(law_from_delay[j]);
    return sensed;
  };
  const int total = 2 * n + nk + np;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(total);
  x0.head(n) = nominal.states[first];
  x0.segment(n, n) = nominal.states[first];
  Eigen::MatrixXd out(static_cast<Eigen::Index>(times.size()), plant_output::kCount);
  integrate_through(
      total,
      [&](double t, const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::VectorXd> sd) {
        const sim::ControlInputs u_nom = held(t);
        const Eigen::VectorXd dy = deviation(t, s);
        const auto xk = s.segment(2 * n, nk);
        const auto xp = s.segment(2 * n + nk, np);
        const Eigen::VectorXd sensed = law_input(dy, xp);
        const Eigen::VectorXd du = law.c * xk + law.d * v;
        sim::ControlInputs u = u_nom;
        for (std::size_t c = 0; c < 3; ++c)
          u.surface_commands_rad[c] += du(static_cast<Eigen::Index>(c));
        u.surface_commands_rad[0] += elevator_rad(t);
        u.throttle += du(3);
        d.derivative(t, s.head(n), u_nom, ctx_nom, sd.head(n));
        d.derivative(t, s.segment(n, n), u, ctx, sd.segment(n, n));
        sd.segment(2 * n, nk) = law.a * xk + law.b * v;
        sd.segment(2 * n + nk, np) = delays.a * xp + delays.b * sensed;
        return sd.allFinite() ? 0 : 1;
      },
      x0, times, breakpoints,
      [&](std::size_t k, const Eigen::VectorXd& s) {
        out.row(static_cast<Eigen::Index>(k)) = deviation(times[k], s).transpose();
      });
  return out;
}

}  // namespace hale::linearize::testing
