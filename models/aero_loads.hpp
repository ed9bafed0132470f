#pragma once
// Strip aerodynamics on the deformed aircraft. Each strip's velocity relative to the air is the
// rigid motion plus the elastic velocity from the mode shapes minus the local wind; its angle of
// attack includes twist, elastic rotation, downwash (tail) and the finite-span induced angle; the
// section polar gives the loads, which are summed about the CG and projected on the modes.
// With Aircraft::aero.unsteady the circulation lags the three-quarter-chord wash (Wagner) and the
// gust (Kuessner), the tail's downwash lags the wing's wake, and the strips add the apparent-mass
// loads: their rate terms here, their acceleration terms as a mass matrix
// (apparent_mass_per_density) that the equations of motion add to the structural one
// (docs/physics.md, "Unsteady strips"). Hot path: no allocation, no exceptions, no string lookups.
#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "models/aircraft.hpp"

namespace hale::models {

struct AeroState {
  Eigen::Vector3d v_b = Eigen::Vector3d::Zero();      // CG velocity, body axes [m/s]
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();  // [rad/s]
  const double* eta = nullptr;                        // modal coordinates (n_modes)
  const double* eta_dot = nullptr;                    // modal velocities (n_modes)
  std::array<double, kNumControls> controls_rad{};
  double density_kgpm3 = 1.225;
  double cg_height_m = 1000.0;                         // above ground, for ground effect
  Eigen::Matrix3d c_eb = Eigen::Matrix3d::Identity();  // body to earth rotation
  const Eigen::Vector3d* wind_b = nullptr;  // per-strip air velocity in body axes; nullptr = calm
  Eigen::Vector3d wind_cg_b = Eigen::Vector3d::Zero();  // air velocity at the CG, body axes
  // Unsteady model only: the lag states (unsteady_state_count entries, unsteady_state_names
  // order), and the air velocity at each strip's leading edge, where Kuessner's function meets
  // the gust (nullptr: wind_b). lags_settled evaluates as if every lag had reached its input
  // (steady flow: trim, steady derivatives).
  const double* lags = nullptr;
  const Eigen::Vector3d* wind_le_b = nullptr;
  bool lags_settled = false;
};

// Increments that realise the uncertainty factors about the trim point (see aircraft.hpp), and
// loads added at the CG: zero in flight, the inputs through which the linearisation's parameter
// channels act (linearize/analysis_loop.hpp).
struct DerivativeIncrements {
  double alpha_ref_rad = 0.0;
  double delta_cm_alpha = 0.0;  // (k_cm_alpha - 1) * Cm_alpha [1/rad]
  double delta_cm_q = 0.0;      // (k_cm_q - 1) * Cm_q [1/rad], with q c / (2 V)
  double delta_cl_alpha = 0.0;  // (k_cl_alpha - 1) * CL_alpha [1/rad]
  Eigen::Vector3d force_b = Eigen::Vector3d::Zero();   // [N], body axes
  Eigen::Vector3d moment_b = Eigen::Vector3d::Zero();  // [N m], about the CG
};

struct AeroLoads {
  Eigen::Vector3d force_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_b = Eigen::Vector3d::Zero();  // about the CG
  Eigen::VectorXd modal_force;                         // Phi_f^T P for each mode
  double wing_cl = 0.0;  // pressure-weighted mean section c_l of the first surface
  double tail_downwash_rad = 0.0;
  double alpha_rad = 0.0;     // aircraft angle of attack (CG, air-relative)
  double airspeed_mps = 0.0;  // true airspeed at the CG
  double dynamic_pressure_pa = 0.0;
};

// A strip's flow between the steps of compute_aero_loads (which solves the induced-angle
// equation of a surface's strips together): deformed position and section axes, the section's
// velocity components, the angle it meets, the induced-angle factor, the control's deflection
// and lift, the unsteady model's apparent-mass loads, and the effective angle.
struct StripFlow {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  Eigen::Vector3d xc = Eigen::Vector3d::Zero(), yc = Eigen::Vector3d::Zero(),
                  zc = Eigen::Vector3d::Zero();
  Eigen::Vector3d apparent_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d apparent_moment = Eigen::Vector3d::Zero();
  double u = 0.0, w = 0.0, v2 = 0.0, speed = 0.0;
  double phi = 0.0, kappa = 0.0, delta = 0.0, dcl = 0.0;
  double alpha_rad = 0.0;
  bool moving = false;  // air speed in the section plane above 1e-4 m/s
  bool converged = false;
};

// Per-run scratch space (sized once): per-strip results for outputs and load recovery.
struct AeroWorkspace {
  std::vector<Eigen::Vector3d> strip_force_b;
  std::vector<Eigen::Vector3d> strip_moment_b;    // section moment about its quarter chord
  std::vector<Eigen::Vector3d> strip_position_b;  // deformed position
  std::vector<double> strip_alpha_rad;            // effective angle of attack
  // 6 per strip (translation, rotation): elastic displacement, elastic rate, and the strip's
  // force and section moment for the projection onto the modes.
  Eigen::VectorXd strip_motion, strip_rate, strip_load;
  // Unsteady model: each lag state's input (the value it settles to) and its derivative.
  Eigen::VectorXd lag_input, lag_rate;
  std::vector<StripFlow> strip_flow;
  void resize(std::size_t n_strips, Eigen::Index n_lags = 0);
};

// The unsteady model's states (none for the quasi-steady model): per strip, in strip order, the
// kUnsteadyStripStates lags of models/unsteady_aero.hpp ("<surface>_strip<NN>_wagner_lag_1_mps",
// NN counted from 01 within the surface), then per surface with a downwash source, in surface
// order, its lagged downwash ("<surface>_downwash_lag_rad").
[[nodiscard]] Eigen::Index unsteady_state_count(const Aircraft& aircraft);
[[nodiscard]] std::vector<std::string> unsteady_state_names(const Aircraft& aircraft);

// The apparent mass of the strips per unit air density [kg / (kg/m^3) and the like], over the
// accelerations (body velocity rate, body angular acceleration, modal accelerations): symmetric,
// positive semi-definite, 6 + n_modes square, for the undeformed strips (the small-motion
// linearisation the mode shapes make too). Zero for the quasi-steady model.
[[nodiscard]] Eigen::MatrixXd apparent_mass_per_density(const Aircraft& aircraft);

// The loads per unit of each derivative increment at an air state: the aircraft's loads gain
// moment_y += delta_cm_alpha * cm_alpha_nm + delta_cm_q * cm_q_nm and force += delta_cl_alpha *
// cl_alpha_n. Linear in the increments, so the factors enter the loads affinely.
struct IncrementArguments {
  double cm_alpha_nm = 0.0;  // qbar S c (alpha - alpha_ref)
  double cm_q_nm = 0.0;      // qbar S c q c / (2 V)
  Eigen::Vector3d cl_alpha_n =
      Eigen::Vector3d::Zero();  // qbar S (alpha - alpha_ref) lift direction
};
// From the air data of `loads` (alpha, airspeed, dynamic pressure at the CG) and the pitch rate;
// zero below 1e-6 m/s of airspeed.
IncrementArguments increment_arguments(const ReferenceGeometry& reference, const AeroLoads& loads,
                                       double pitch_rate_radps, double alpha_ref_rad);

// Evaluates the aerodynamic loads; `loads.modal_force` must have n_modes entries.
void compute_aero_loads(const Aircraft& aircraft, const AeroState& state,
                        const DerivativeIncrements& increments, AeroWorkspace& work,
                        AeroLoads& loads);

// Ground-effect reduction of the induced angle (McCormick): phi = (16 h/b)^2 / (1 + (16 h/b)^2).
double ground_effect_factor(double height_m, double span_m);

}  // namespace hale::models
