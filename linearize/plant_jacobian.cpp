#include "linearize/plant_jacobian.hpp"

#include <cmath>

#include "common/error.hpp"

namespace hale::linearize {
namespace {

using models::SensorChannel;

// "rad/s" -> "radps", "m/s" -> "mps": units as name suffixes.
std::string unit_suffix(std::string_view unit) {
  std::string s;
  for (char c : unit) s += c == '/' ? std::string("p") : std::string(1, c);
  return s;
}

// Plant inputs are perturbed where the simulator reads them: surface commands and throttle in the
// held inputs, the wind in the uniform wind, the parameter loads in the increments.
void apply_input(sim::ControlInputs& u, sim::DynamicsContext& ctx, int input, double delta) {
  namespace pin = plant_parameter_input;
  if (input < plant_input::kThrottle)
    u.surface_commands_rad[static_cast<std::size_t>(input)] += delta;
  else if (input == plant_input::kThrottle)
    u.throttle += delta;
  else if (input < plant_input::kCount)
    ctx.wind.uniform_e(input - plant_input::kWindNorth) += delta;
  else if (input == pin::kForceX)
    ctx.increments.force_b.x() += delta;
  else if (input == pin::kForceZ)
    ctx.increments.force_b.z() += delta;
  else
    ctx.increments.moment_b.y() += delta;
}

double input_value(const sim::ControlInputs& u, const sim::DynamicsContext& ctx, int input) {
  namespace pin = plant_parameter_input;
  if (input < plant_input::kThrottle)
    return u.surface_commands_rad[static_cast<std::size_t>(input)];
  if (input == plant_input::kThrottle) return u.throttle;
  if (input < plant_input::kCount) return ctx.wind.uniform_e(input - plant_input::kWindNorth);
  if (input == pin::kForceX) return ctx.increments.force_b.x();
  if (input == pin::kForceZ) return ctx.increments.force_b.z();
  return ctx.increments.moment_b.y();
}

// f(x, u) and the outputs y; with the parameter outputs when y has room for them (they read the
// air data the derivative has just recorded).
void evaluate(const sim::Dynamics& dynamics, double t, const Eigen::VectorXd& x,
              const sim::ControlInputs& u, sim::DynamicsContext& ctx, Eigen::VectorXd& f,
              Eigen::VectorXd& y) {
  namespace pout = plant_parameter_output;
  dynamics.derivative(t, x, u, ctx, f);
  plant_outputs(dynamics, t, x, ctx, y.head(plant_output::kCount));
  if (y.size() == plant_output::kCount) return;
  const models::IncrementArguments a =
      models::increment_arguments(dynamics.aircraft().reference, ctx.record.aero,
                                  x(sim::StateLayout::kRate + 1), ctx.increments.alpha_ref_rad);
  y(pout::kCmAlpha) = a.cm_alpha_nm;
  y(pout::kCmQ) = a.cm_q_nm;
  y(pout::kClAlphaX) = a.cl_alpha_n.x();
  y(pout::kClAlphaZ) = a.cl_alpha_n.z();
}

}  // namespace

std::string sensor_output_name(SensorChannel channel) {
  return "sensed_" + std::string(models::sensor_channel_name(channel)) + "_" +
         unit_suffix(models::sensor_channel_unit(channel));
}

Eigen::VectorXd state_step_scales(const sim::StateLayout& layout) {
  // Every state's unit is SI and of order one at takeoff, so one absolute part of 1 unit serves
  // all of them (kept as a vector so that a state class can be given its own scale).
  return Eigen::VectorXd::Ones(layout.size());
}

void plant_outputs(const sim::Dynamics& dynamics, double t,
                   const Eigen::Ref<const Eigen::VectorXd>& x, const sim::DynamicsContext& ctx,
                   Eigen::Ref<Eigen::VectorXd> y) {
  const models::SensorSample s = dynamics.filtered_sensors(t, x, ctx);
  for (std::size_t c = 0; c < models::kSensorChannelCount; ++c)
    y(plant_output::kFirstSensor + static_cast<Eigen::Index>(c)) = s[c];
  y(plant_output::kAltitude) = -x(sim::StateLayout::kPosition + 2);
}

PlantLinearization linearize_plant(const sim::Dynamics& dynamics, const OperatingPoint& point,
                                   const JacobianOptions& options) {
  const auto& layout = dynamics.layout();
  const int n = layout.size();
  HALE_DEMAND(point.state.size() == n, "operating point state has the layout's size");
  HALE_DEMAND(options.step_ratio > 0.0, "positive finite-difference step ratio");
  const int m = options.parameter_channels ? plant_parameter_input::kEnd : plant_input::kCount;
  const int p = options.parameter_channels ? plant_parameter_output::kEnd : plant_output::kCount;
  const double t = point.time_s;

  sim::DynamicsContext ctx = dynamics.make_context();
  ctx.increments = point.increments;
  ctx.on_trailer = false;
  ctx.wind.enabled = false;  // only the uniform wind, which is the perturbed input

  PlantLinearization lin;
  lin.point = point;
  lin.xdot = Eigen::VectorXd(n);
  lin.y = Eigen::VectorXd(p);
  evaluate(dynamics, t, point.state, point.inputs, ctx, lin.xdot, lin.y);

  StateSpace& ss = lin.model;
  ss.a = Eigen::MatrixXd(n, n);
  ss.b = Eigen::MatrixXd(n, m);
  ss.c = Eigen::MatrixXd(p, n);
  ss.d = Eigen::MatrixXd(p, m);

  Eigen::VectorXd x = point.state;
  Eigen::VectorXd f_plus(n), f_minus(n), y_plus(p), y_minus(p);
  lin.state_magnitude = point.state.cwiseAbs() + state_step_scales(layout);
  lin.input_magnitude = Eigen::VectorXd(m);
  for (int i = 0; i < n; ++i) {
    const double h = options.step_ratio * lin.state_magnitude(i);
    x(i) = point.state(i) + h;
    const double h_plus = x(i) - point.state(i);  // the step actually represented
    evaluate(dynamics, t, x, point.inputs, ctx, f_plus, y_plus);
    x(i) = point.state(i) - h;
    const double h_minus = point.state(i) - x(i);
    evaluate(dynamics, t, x, point.inputs, ctx, f_minus, y_minus);
    x(i) = point.state(i);
    ss.a.col(i) = (f_plus - f_minus) / (h_plus + h_minus);
    ss.c.col(i) = (y_plus - y_minus) / (h_plus + h_minus);
  }
  sim::ControlInputs u = point.inputs;
  for (int j = 0; j < m; ++j) {
    lin.input_magnitude(j) = std::abs(input_value(u, ctx, j)) + options.input_scale;
    const double h = options.step_ratio * lin.input_magnitude(j);
    apply_input(u, ctx, j, h);
    evaluate(dynamics, t, x, u, ctx, f_plus, y_plus);
    apply_input(u, ctx, j, -2.0 * h);
    evaluate(dynamics, t, x, u, ctx, f_minus, y_minus);
    apply_input(u, ctx, j, h);
    ss.b.col(j) = (f_plus - f_minus) / (2.0 * h);
    ss.d.col(j) = (y_plus - y_minus) / (2.0 * h);
  }

  ss.state_names = layout.names();
  ss.input_names = {"elevator_cmd_rad", "aileron_cmd_rad", "rudder_cmd_rad", "throttle_cmd",
                    "wind_north_mps",   "wind_east_mps",   "wind_down_mps"};
  for (std::size_t c = 0; c < models::kSensorChannelCount; ++c)
    ss.output_names.push_back(sensor_output_name(static_cast<SensorChannel>(c)));
  ss.output_names.emplace_back("altitude_m");
  if (options.parameter_channels) {
    for (const char* name : {"increment_force_x_n", "increment_force_z_n", "increment_moment_y_nm"})
      ss.input_names.emplace_back(name);
    for (const char* name : {"argument_cm_alpha_nm", "argument_cm_q_nm", "argument_cl_alpha_x_n",
                             "argument_cl_alpha_z_n"})
      ss.output_names.emplace_back(name);
  }
  ss.validate();
  if (!(ss.a.allFinite() && ss.b.allFinite() && ss.c.allFinite() && ss.d.allFinite())) {
    lin.ok = false;
    lin.reason = "non-finite Jacobian entry at t = " + std::to_string(t) +
                 " s (the right-hand side is not finite near the operating point)";
  }
  return lin;
}

}  // namespace hale::linearize
