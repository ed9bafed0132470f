#include "sim/state_layout.hpp"

namespace hale::sim {

Eigen::VectorXd StateLayout::tolerance_scales() const {
  Eigen::VectorXd s(size());
  s.segment<3>(kPosition).setConstant(1.0);
  s.segment<3>(kEuler).setConstant(0.01);
  s.segment<3>(kVelocity).setConstant(1.0);
  s.segment<3>(kRate).setConstant(0.1);
  s.segment(eta(), n_modes_).setConstant(0.1);
  s.segment(eta_dot(), n_modes_).setConstant(1.0);
  for (int c = 0; c < models::kNumControls; ++c) {
    s(actuator(static_cast<models::Control>(c))) = 0.01;
    s(actuator(static_cast<models::Control>(c)) + 1) = 0.1;
  }
  s(motor()) = 1.0;
  for (std::size_t c = 0; c < models::kSensorChannelCount; ++c) {
    const auto ch = static_cast<models::SensorChannel>(c);
    const std::string_view unit = models::sensor_channel_unit(ch);
    const double scale = unit == "rad" ? 0.01 : unit == "rad/s" ? 0.1 : 1.0;
    s(sensor(ch)) = scale;
    s(sensor(ch) + 1) = 10.0 * scale;  // the filters' rates: scale times ~10 rad/s bandwidth
  }
  for (int i = 0; i < aero_lag_count(); ++i) {
    const std::string& name = aero_lag_names_[static_cast<std::size_t>(i)];
    const bool angle = name.size() > 4 && name.compare(name.size() - 4, 4, "_rad") == 0;
    s(aero_lags() + i) = angle ? 0.01 : 1.0;
  }
  return s;
}

std::vector<std::string> StateLayout::names() const {
  std::vector<std::string> n = {"x_e_m",     "y_e_m",   "z_e_m",   "roll_rad",
                                "pitch_rad", "yaw_rad", "u_b_mps", "v_b_mps",
                                "w_b_mps",   "p_radps", "q_radps", "r_radps"};
  for (int i = 0; i < n_modes_; ++i) n.push_back("eta" + std::to_string(i + 1));
  for (int i = 0; i < n_modes_; ++i) n.push_back("eta" + std::to_string(i + 1) + "_dot");
  for (const char* c : {"elevator", "aileron", "rudder"}) {
    n.push_back(std::string(c) + "_rad");
    n.push_back(std::string(c) + "_rate_radps");
  }
  n.emplace_back("motor_speed_rps");
  for (std::size_t c = 0; c < models::kSensorChannelCount; ++c) {
    const auto ch = static_cast<models::SensorChannel>(c);
    const std::string base = "sensor_" + std::string(models::sensor_channel_name(ch));
    n.push_back(base + "_filtered");
    n.push_back(base + "_filtered_rate");
  }
  n.insert(n.end(), aero_lag_names_.begin(), aero_lag_names_.end());
  return n;
}

}  // namespace hale::sim
