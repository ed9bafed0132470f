#pragma once
// The linear plant of Eq. 15 at one operating point, by central differences on the full
// nonlinear right-hand side (aircraft, structure, actuators, motor and sensor filters):
//   dx' = A dx + B_u du + B_d dw,   dy = C dx + D_u du + D_d dw.
// Inputs u: the surface commands and the throttle the FCS sends; d: a uniform wind (NED) over the
// whole aircraft. Outputs y: the filtered sensor outputs the FCS reads (before delay and noise)
// and the CG altitude h = -z_e. Free flight (not on the trailer).
//
// Step for state i: h_i = step_ratio * (|x_i| + scale_i), a relative part plus an absolute part
// in the state's own unit (scale_i, see state_step_scales); inputs likewise. With the default
// ratio 1e-5 the truncation error O(h^2) and the round-off error O(eps/h) of the central
// difference balance near 1e-10 relative for right-hand sides of unit scale.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "linearize/state_space.hpp"
#include "models/aero_loads.hpp"
#include "sim/dynamics.hpp"

namespace hale::linearize {

// Plant input order.
namespace plant_input {
inline constexpr int kElevator = 0;   // rad
inline constexpr int kAileron = 1;    // rad
inline constexpr int kRudder = 2;     // rad
inline constexpr int kThrottle = 3;   // 1
inline constexpr int kWindNorth = 4;  // m/s, NED components of a uniform wind
inline constexpr int kWindEast = 5;
inline constexpr int kWindDown = 6;
inline constexpr int kCount = 7;
}  // namespace plant_input

// Plant output order: the filtered sensor outputs in models::SensorChannel order, then h.
namespace plant_output {
inline constexpr int kFirstSensor = 0;
inline constexpr int kAltitude = static_cast<int>(models::kSensorChannelCount);  // CG, m
inline constexpr int kCount = kAltitude + 1;
}  // namespace plant_output

// With JacobianOptions::parameter_channels the plant has, after these, the loads through which
// the derivative factors act (models::DerivativeIncrements, at the CG in body axes) as inputs and
// the loads per unit increment (models::IncrementArguments) as outputs: the factors' effect is
// then exactly load = increment * argument, the parameter channels of the analysis loop.
namespace plant_parameter_input {
inline constexpr int kForceX = plant_input::kCount;  // N
inline constexpr int kForceZ = kForceX + 1;          // N
inline constexpr int kMomentY = kForceX + 2;         // N m
inline constexpr int kEnd = kForceX + 3;
}  // namespace plant_parameter_input
namespace plant_parameter_output {
inline constexpr int kCmAlpha = plant_output::kCount;  // N m per unit delta_cm_alpha
inline constexpr int kCmQ = kCmAlpha + 1;              // N m per unit delta_cm_q
inline constexpr int kClAlphaX = kCmAlpha + 2;         // N per unit delta_cl_alpha, body x
inline constexpr int kClAlphaZ = kCmAlpha + 3;         // body z
inline constexpr int kEnd = kCmAlpha + 4;
}  // namespace plant_parameter_output

// Name of the plant output of a sensor channel, e.g. "sensed_pitch_rate_radps".
std::string sensor_output_name(models::SensorChannel channel);

struct OperatingPoint {
  double time_s = 0.0;
  Eigen::VectorXd state;
  sim::ControlInputs inputs;
  models::DerivativeIncrements increments;  // realise the aircraft's uncertainty factors
};

struct JacobianOptions {
  double step_ratio = 1e-5;
  double input_scale = 1.0;         // absolute step part of every input (rad, 1, m/s, N, N m)
  bool parameter_channels = false;  // the inputs and outputs of the derivative factors (above)
};

// The absolute step part of every state, in the state's unit: 1 m for positions, 1 rad for
// angles, 1 m/s for velocities, 1 rad/s for rates, 1 for modal coordinates and their rates,
// 1 rad and 1 rad/s for the actuators, 1 rev/s for the motor, 1 (channel unit) for the sensor
// filters. The relative part dominates where |x_i| > 1 (forward speed, motor speed).
Eigen::VectorXd state_step_scales(const sim::StateLayout& layout);

struct PlantLinearization {
  StateSpace model;  // inputs plant_input (then plant_parameter_input), outputs plant_output
                     // (then plant_parameter_output), states as sim::StateLayout
  OperatingPoint point;
  Eigen::VectorXd xdot;  // f(x0, u0): not zero along a trajectory
  Eigen::VectorXd y;     // outputs at the operating point
  // |x0_i| + scale_i and |u0_j| + input_scale: the magnitudes the steps are relative to.
  Eigen::VectorXd state_magnitude, input_magnitude;
  bool ok = true;  // false: a non-finite entry, explained in `reason`
  std::string reason;
};

// The outputs of a state: filtered sensors and h.
void plant_outputs(const sim::Dynamics& dynamics, double t,
                   const Eigen::Ref<const Eigen::VectorXd>& x, const sim::DynamicsContext& ctx,
                   Eigen::Ref<Eigen::VectorXd> y);

PlantLinearization linearize_plant(const sim::Dynamics& dynamics, const OperatingPoint& point,
                                   const JacobianOptions& options = {});

}  // namespace hale::linearize
