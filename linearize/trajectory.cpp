#include "linearize/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "common/interpolation.hpp"

namespace hale::linearize {

sim::Scenario nominal_scenario(sim::Scenario scenario) {
  scenario.wind.enabled = false;
  scenario.sensor_noise = false;
  scenario.output_decimation = 1;
  return scenario;
}

NominalTrajectory::NominalTrajectory(
    const sim::Dynamics& dynamics, const sim::SimulationResult& result,
    const std::optional<models::DerivativeIncrements>& model_increments)
    : dynamics_(&dynamics),
      times_(result.state_times_s),
      states_(result.states),
      inputs_(result.inputs),
      increments_(result.trim.increments),
      model_increments_(model_increments.value_or(result.trim.increments)) {
  HALE_DEMAND(
      times_.size() >= 2 && states_.size() == times_.size() && inputs_.size() == times_.size(),
      "nominal trajectory needs the recorded states of a run (record_states)");
  for (const auto& x : states_) HALE_DEMAND(x.size() == dynamics.layout().size(), "state size");
}

OperatingPoint NominalTrajectory::at(double t) const {
  HALE_DEMAND(t >= times_.front() - 1e-9 && t <= times_.back() + 1e-9,
              "operating point inside the recorded trajectory");
  // Sample k with t_k <= t < t_k+1 (within round-off of a sample time, that sample itself).
  const std::size_t k = last_at_or_below(times_, t + 1e-9);
  OperatingPoint op;
  op.time_s = t;
  op.inputs = inputs_[k];
  op.increments = model_increments_;
  if (k + 1 >= times_.size() || std::abs(t - times_[k]) <= 1e-9) {
    op.state = states_[k];
    return op;
  }
  // Cubic Hermite on [t_k, t_k+1] under the command held over that sample.
  sim::DynamicsContext ctx = dynamics_->make_context();
  ctx.increments = increments_;
  ctx.wind.enabled = false;
  const int n = dynamics_->layout().size();
  Eigen::VectorXd f0(n), f1(n);
  dynamics_->derivative(times_[k], states_[k], inputs_[k], ctx, f0);
  dynamics_->derivative(times_[k + 1], states_[k + 1], inputs_[k], ctx, f1);
  const double dt = times_[k + 1] - times_[k];
  const double s = (t - times_[k]) / dt;
  const double h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
  const double h10 = s * (1.0 - s) * (1.0 - s);
  const double h01 = s * s * (3.0 - 2.0 * s);
  const double h11 = s * s * (s - 1.0);
  op.state = h00 * states_[k] + h10 * dt * f0 + h01 * states_[k + 1] + h11 * dt * f1;
  return op;
}

NominalRun fly_nominal(const sim::Scenario& scenario) {
  NominalRun run;
  run.scenario = nominal_scenario(scenario);
  sim::SimulationOptions opt;
  opt.record_states = true;
  run.result = sim::simulate(run.scenario, opt);
  run.ok = run.result.status == sim::RunStatus::kOk;
  if (!run.ok)
    run.reason =
        std::string("nominal run ") + sim::to_string(run.result.status) + ": " + run.result.reason;
  return run;
}

std::vector<double> uniform_grid(double t0_s, double t1_s, double dt_s) {
  if (!(dt_s > 0.0) || !(t1_s > t0_s))
    throw InputError("time grid: step " + std::to_string(dt_s) + " s on [" + std::to_string(t0_s) +
                     ", " + std::to_string(t1_s) +
                     "] s, expected a step > 0 on an interval of positive length");
  const double steps = (t1_s - t0_s) / dt_s;
  const long n = std::lround(steps);
  if (std::abs(steps - static_cast<double>(n)) > 1e-9 * std::max(1.0, steps)) {
    std::ostringstream s;
    s << "time grid: the horizon [" << t0_s << ", " << t1_s << "] s is not a whole number of "
      << dt_s << " s steps";
    throw InputError(s.str());
  }
  std::vector<double> t(static_cast<std::size_t>(n + 1));
  for (long k = 0; k <= n; ++k)
    t[static_cast<std::size_t>(k)] = t0_s + static_cast<double>(k) * dt_s;
  t.back() = t1_s;
  return t;
}

LtvPlant linearize_along(const sim::Dynamics& dynamics, const NominalTrajectory& trajectory,
                         const std::vector<double>& times, const JacobianOptions& options) {
  LtvPlant out;
  out.points.resize(times.size());
  const auto count = static_cast<long>(times.size());
#pragma omp parallel for schedule(dynamic)
  for (long k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    out.points[i] = linearize_plant(dynamics, trajectory.at(times[i]), options);
  }
  for (const auto& p : out.points)
    if (!p.ok) {
      out.ok = false;
      out.reason = p.reason;
      break;
    }
  return out;
}

}  // namespace hale::linearize
