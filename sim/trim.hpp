#pragma once
// Trim: the rigid and static-aeroelastic equilibrium at a given EAS, altitude and flight-path
// angle (wings level, symmetric). Unknowns: angle of attack, elevator, motor speed and the modal
// deflections; equations: zero body accelerations (u, w, q) and zero modal accelerations.
// Damped Newton with a central-difference Jacobian and a backtracking line search.
#include <Eigen/Core>

#include <string>

#include "models/aero_loads.hpp"
#include "sim/dynamics.hpp"

namespace hale::sim {

// The flight conditions the simulator accepts (a scenario's `initial`, `hale trim`): the take-off
// and climb envelope of the aircraft this toolkit models, inside the atmosphere model's range.
inline constexpr double kMinVeasMps = 1.0;
inline constexpr double kMaxVeasMps = 100.0;
inline constexpr double kMinAltitudeM = 0.0;
inline constexpr double kMaxAltitudeM = 30000.0;
inline constexpr double kMaxAbsGammaDeg = 30.0;

struct TrimTarget {
  double veas_mps = 10.0;
  double altitude_m = 0.0;
  double gamma_rad = 0.0;
};

struct TrimOptions {
  double residual_tolerance = 1e-10;  // scaled residual norm (accelerations in g, rad/s^2, modal)
  int max_iterations = 60;
  double alpha_stall_margin_rad = 0.0;  // trim fails if alpha is above stall minus this
};

struct TrimResult {
  bool converged = false;
  std::string reason;  // why it failed, e.g. "needs elevator -32 deg, limit -25 deg"
  int iterations = 0;
  double residual_norm = 0.0;
  double alpha_rad = 0.0;
  double pitch_rad = 0.0;
  double elevator_rad = 0.0;
  double throttle = 0.0;
  double motor_speed_rps = 0.0;
  double thrust_n = 0.0;
  double tas_mps = 0.0;
  double tip_deflection_m = 0.0;  // wing tip up relative to the root
  double stall_alpha_rad = 0.0;
  Eigen::VectorXd state;  // full simulator state at trim (sensor filters settled)
  ControlInputs inputs;   // commands that hold the trim
  // Aircraft derivatives identified at the trim (modes frozen), and the increments that realise
  // the aircraft's uncertainty factors about this trim point.
  double cm_alpha_per_rad = 0.0;
  double cm_q_per_rad = 0.0;
  double cl_alpha_per_rad = 0.0;
  models::DerivativeIncrements increments;
};

TrimResult trim(const Dynamics& dynamics, const TrimTarget& target,
                const TrimOptions& options = {});

// The increments that realise derivative factors about a trim point: (k - 1) times the trim's
// derivative for C_m_alpha, C_m_q and C_L_alpha, referred to the trim's angle of attack.
models::DerivativeIncrements derivative_increments(const TrimResult& trim,
                                                   const models::UncertaintyFactors& factors);

// Aircraft coefficients (C_L, C_m about the CG) of a state, with the given increments, in steady
// flow (the unsteady model's lags settled at that state).
struct AircraftCoefficients {
  double cl = 0.0;
  double cm = 0.0;
};
AircraftCoefficients aircraft_coefficients(const Dynamics& dynamics, const Eigen::VectorXd& state,
                                           const models::DerivativeIncrements& increments);

// Wing-tip deflection (up positive, relative to the centre node) of a modal state.
double tip_deflection_m(const models::Aircraft& aircraft,
                        const Eigen::Ref<const Eigen::VectorXd>& eta);

}  // namespace hale::sim
