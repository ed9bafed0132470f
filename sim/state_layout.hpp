#pragma once
// Where each state lives in the simulator's state vector, with names and units for outputs and
// linearisation. Rigid body (Eq. 13): NED position of the CG, Euler angles (roll, pitch, yaw;
// takeoff stays far from the +-90 deg pitch singularity), body velocity, body rates. Structure
// (Eq. 14): modal coordinates and their rates. Then actuators (position, rate), motor speed and
// the second-order sensor filters (output, output rate) per channel. Last, with the unsteady
// aerodynamic model only, its lag states (models::unsteady_state_names: the strips' Wagner and
// Kuessner lags, then the downwash lags).
#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

#include "models/lifting_surface.hpp"
#include "models/sensor.hpp"

namespace hale::sim {

class StateLayout {
 public:
  static constexpr int kPosition = 0;  // x_e, y_e, z_e [m]
  static constexpr int kEuler = 3;     // phi, theta, psi [rad]
  static constexpr int kVelocity = 6;  // u, v, w [m/s]
  static constexpr int kRate = 9;      // p, q, r [rad/s]
  static constexpr int kRigidCount = 12;

  explicit StateLayout(int n_modes, std::vector<std::string> aero_lag_names = {})
      : n_modes_(n_modes), aero_lag_names_(std::move(aero_lag_names)) {}

  [[nodiscard]] int n_modes() const { return n_modes_; }
  [[nodiscard]] int eta() const { return kRigidCount; }
  [[nodiscard]] int eta_dot() const { return kRigidCount + n_modes_; }
  [[nodiscard]] int actuator(models::Control c) const {
    return kRigidCount + 2 * n_modes_ + 2 * static_cast<int>(c);
  }
  [[nodiscard]] int motor() const { return kRigidCount + 2 * n_modes_ + 2 * models::kNumControls; }
  [[nodiscard]] int sensor(models::SensorChannel c) const {
    return motor() + 1 + 2 * static_cast<int>(c);
  }
  [[nodiscard]] int aero_lags() const {
    return motor() + 1 + 2 * static_cast<int>(models::kSensorChannelCount);
  }
  [[nodiscard]] int aero_lag_count() const { return static_cast<int>(aero_lag_names_.size()); }
  [[nodiscard]] int size() const { return aero_lags() + aero_lag_count(); }

  // A typical size of each state (its unit per entry), the scale of its absolute integration
  // tolerance: 1 m of position, 0.01 rad of attitude, 1 m/s, 0.1 rad/s, 0.1 of a modal amplitude
  // (the shipped mass-normalised modes move the wing tip by about 0.35 m per unit), 1 per second
  // of modal rate, 0.01 rad and 0.1 rad/s for surfaces, 1 rev/s of motor speed, and for each
  // sensor filter the scale of the quantity it measures; 1 m/s for the aerodynamic lags of the
  // washes and 0.01 rad for a lagged downwash.
  [[nodiscard]] Eigen::VectorXd tolerance_scales() const;

  // "name_unit" for every state, in order.
  [[nodiscard]] std::vector<std::string> names() const;

 private:
  int n_modes_;
  std::vector<std::string> aero_lag_names_;
};

}  // namespace hale::sim
