#pragma once
// The equations of motion of the flexible aircraft (paper Eqs. 13-14), assembled from the
// component models: rigid body in mean axes, modal structure, strip aerodynamics, propulsion,
// actuators, motor and sensor filters. `Dynamics` is immutable and shared; every run owns a
// `DynamicsContext` with its wind, flight phase and scratch space.
#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

#include "models/aero_loads.hpp"
#include "models/aircraft.hpp"
#include "sim/state_layout.hpp"
#include "sim/wind_field.hpp"

namespace hale::sim {

// Commands held constant over one flight-control sample (zero-order hold).
struct ControlInputs {
  std::array<double, models::kNumControls> surface_commands_rad{};
  double throttle = 0.0;
};

// Loads and air data of the last evaluation, for outputs and load recovery.
struct EvaluationRecord {
  models::AeroLoads aero;
  Eigen::Vector3d propulsion_force_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d propulsion_moment_b = Eigen::Vector3d::Zero();
  double thrust_n = 0.0;
  double shaft_power_w = 0.0;
  double advance_ratio = 0.0;
  double density_kgpm3 = 0.0;
  double tas_mps = 0.0;
  double veas_mps = 0.0;
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
};

struct DynamicsContext {
  models::DerivativeIncrements increments;
  WindField wind;
  bool on_trailer = false;  // rigid-body states held by the launch trailer
  models::AeroWorkspace aero_work;
  std::vector<Eigen::Vector3d> wind_b;     // per strip
  std::vector<Eigen::Vector3d> wind_le_b;  // per strip leading edge (unsteady model)
  Eigen::VectorXd modal_force;
  Eigen::VectorXd generalised_load, generalised_work;  // unsteady model: 6 + n_modes each
  EvaluationRecord record;
};

class Dynamics {
 public:
  explicit Dynamics(std::shared_ptr<const models::Aircraft> aircraft);

  [[nodiscard]] const StateLayout& layout() const { return layout_; }
  [[nodiscard]] const models::Aircraft& aircraft() const { return *aircraft_; }
  [[nodiscard]] const std::shared_ptr<const models::Aircraft>& aircraft_ptr() const {
    return aircraft_;
  }
  [[nodiscard]] DynamicsContext make_context() const;

  // xdot = f(t, x, u). Allocates nothing.
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const ControlInputs& u,
                  DynamicsContext& ctx, Eigen::Ref<Eigen::VectorXd> xdot) const;

  // Sets the aerodynamic lag states of x to the values they settle to at the rest of x (steady
  // flow); nothing for the quasi-steady model. Allocates nothing.
  void settle_aero_lags(double t, Eigen::Ref<Eigen::VectorXd> x, DynamicsContext& ctx) const;

  // What each sensor senses before its filter: body rates and attitude at the inertial sensors
  // (with the elastic motion of the fuselage), EAS at the air-data probe, CG altitude, climb rate.
  [[nodiscard]] models::SensorSample sensed_signals(double t,
                                                    const Eigen::Ref<const Eigen::VectorXd>& x,
                                                    const DynamicsContext& ctx) const;

  // The filtered sensor outputs in the state vector (before delay, noise and bias).
  [[nodiscard]] models::SensorSample filtered_sensors(double t,
                                                      const Eigen::Ref<const Eigen::VectorXd>& x,
                                                      const DynamicsContext& ctx) const;

  // Body-to-earth rotation from the Euler angles in x.
  [[nodiscard]] static Eigen::Matrix3d body_to_earth(const Eigen::Ref<const Eigen::VectorXd>& x);

 private:
  [[nodiscard]] models::SensorSample sensed_from(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                 const Eigen::Matrix3d& c_eb, double density_kgpm3,
                                                 const Eigen::Vector3d& wind_at_probe_b) const;
  // The air state of x for the aerodynamic loads (fills the context's per-strip winds).
  [[nodiscard]] models::AeroState aero_state(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                             const Eigen::Matrix3d& c_eb, double density_kgpm3,
                                             DynamicsContext& ctx) const;
  // Unsteady model: (M + rho M_a)^-1 applied to load, in place (6 + n_modes entries, or n_modes
  // with the rigid body held), from M^-1/2 M_a M^-1/2 = U diag(lambda) U^T, P = M^-T/2 U:
  // (M + rho M_a)^-1 = P diag(1 / (1 + rho lambda)) P^T, exact at every density.
  struct ApparentMassSolver {
    Eigen::MatrixXd p;
    Eigen::VectorXd lambda;
    static ApparentMassSolver make(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& apparent);
    void apply(double density_kgpm3, Eigen::Ref<Eigen::VectorXd> load,
               Eigen::Ref<Eigen::VectorXd> work) const;
  };
  std::shared_ptr<const models::Aircraft> aircraft_;
  StateLayout layout_;
  ApparentMassSolver free_solver_;      // rigid body and modes
  ApparentMassSolver held_solver_;      // modes only (on the trailer)
  Eigen::MatrixXd mass_inv_;            // M_ff^-1
  Eigen::MatrixXd mass_inv_stiffness_;  // M_ff^-1 K_ff
  Eigen::MatrixXd mass_inv_damping_;    // M_ff^-1 D_ff
  Eigen::MatrixXd stiffness_;           // K_ff (unsteady model)
  Eigen::MatrixXd damping_;             // D_ff (unsteady model)
  Eigen::Vector3d forward_most_b_ = Eigen::Vector3d::Zero();
  friend void start_gust(const Dynamics&, const Eigen::Ref<const Eigen::VectorXd>&,
                         DynamicsContext&);
};

// Places the gust front at the aircraft's foremost aerodynamic point (called at the gust start).
void start_gust(const Dynamics& dynamics, const Eigen::Ref<const Eigen::VectorXd>& x,
                DynamicsContext& ctx);

}  // namespace hale::sim
