#include "linearize/analysis_loop.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "linearize/interconnection.hpp"
#include "linearize/plant_jacobian.hpp"

namespace hale::linearize {
namespace {

using models::SensorChannel;

// The law input that reads each sensor channel.
int law_input_of(SensorChannel c) {
  namespace in = fcs::law_input;
  switch (c) {
    case SensorChannel::kPitchRate:
      return in::kPitchRate;
    case SensorChannel::kPitch:
      return in::kPitch;
    case SensorChannel::kRoll:
      return in::kRoll;
    case SensorChannel::kRollRate:
      return in::kRollRate;
    case SensorChannel::kYawRate:
      return in::kYawRate;
    case SensorChannel::kVeas:
      return in::kVeas;
    case SensorChannel::kAltitude:
      return in::kAltitude;
    case SensorChannel::kClimbRate:
      return in::kClimbRate;
  }
  throw LogicError("unknown sensor channel");
}

std::string measured_name(SensorChannel c) {
  std::string s = sensor_output_name(c);
  return "measured" + s.substr(std::string("sensed").size());
}

// The plant output each channel reads and the plant input its load drives.
struct FactorSignals {
  const char* argument;
  const char* load;
};
std::vector<FactorSignals> factor_signals(DerivativeFactor f) {
  switch (f) {
    case DerivativeFactor::kCmAlpha:
      return {{"argument_cm_alpha_nm", "increment_moment_y_nm"}};
    case DerivativeFactor::kCmQ:
      return {{"argument_cm_q_nm", "increment_moment_y_nm"}};
    case DerivativeFactor::kClAlpha:
      return {{"argument_cl_alpha_x_n", "increment_force_x_n"},
              {"argument_cl_alpha_z_n", "increment_force_z_n"}};
  }
  throw LogicError("unknown derivative factor");
}

constexpr const char* kParameterLoads[] = {"increment_force_x_n", "increment_force_z_n",
                                           "increment_moment_y_nm"};

std::vector<std::string> channel_names(const ParameterChannel& c, const char* prefix) {
  const std::string base = std::string(prefix) + factor_name(c.factor);
  if (factor_channel_count(c.factor) == 1) return {base};
  return {base + "_x", base + "_z"};
}

// The parameter channels of the loop (analysis_loop's kDiskLft), or the plant's parameter inputs
// held at zero when there are none.
void connect_parameters(Interconnection& ic, const StateSpace& plant,
                        const std::vector<ParameterChannel>& channels) {
  const bool plant_has_loads = std::find(plant.input_names.begin(), plant.input_names.end(),
                                         kParameterLoads[0]) != plant.input_names.end();
  HALE_DEMAND(channels.empty() || plant_has_loads,
              "parameter channels need the plant's parameter inputs");
  if (!plant_has_loads) return;
  if (channels.empty()) {
    for (const char* load : kParameterLoads) ic.hold_zero(std::string("plant.") + load);
    return;
  }
  std::vector<std::string> driven;
  for (const ParameterChannel& c : channels) {
    const auto signals = factor_signals(c.factor);
    const auto w = parameter_w_names(c);
    const auto v = parameter_v_names(c);
    for (std::size_t i = 0; i < signals.size(); ++i) {
      const std::string argument = std::string("plant.") + signals[i].argument;
      const std::string load = std::string("plant.") + signals[i].load;
      ic.external_input(w[i], load, c.load_scale);
      ic.external_output(v[i], argument, c.half_range * c.derivative_per_rad / c.load_scale);
      if (c.center != c.flown)
        ic.connect(argument, load, (c.center - c.flown) * c.derivative_per_rad);
      driven.emplace_back(signals[i].load);
    }
  }
  for (const char* load : kParameterLoads)
    if (std::find(driven.begin(), driven.end(), load) == driven.end())
      ic.hold_zero(std::string("plant.") + load);
}

}  // namespace

const char* factor_name(DerivativeFactor factor) {
  switch (factor) {
    case DerivativeFactor::kCmAlpha:
      return "cm_alpha";
    case DerivativeFactor::kCmQ:
      return "cm_q";
    case DerivativeFactor::kClAlpha:
      return "cl_alpha";
  }
  throw LogicError("unknown derivative factor");
}

int factor_channel_count(DerivativeFactor factor) {
  return factor == DerivativeFactor::kClAlpha ? 2 : 1;
}

std::vector<std::string> parameter_w_names(const ParameterChannel& channel) {
  return channel_names(channel, "w_");
}
std::vector<std::string> parameter_v_names(const ParameterChannel& channel) {
  return channel_names(channel, "v_");
}

StateSpace sensor_delay_block(const models::SensorSuite& sensors, double extra_delay_s) {
  const auto n = static_cast<Eigen::Index>(models::kSensorChannelCount);
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(n, n);
  s.b = Eigen::MatrixXd::Zero(n, n);
  s.c = Eigen::MatrixXd::Zero(n, n);
  s.d = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto ch = static_cast<SensorChannel>(i);
    const auto p = models::pade_first_order(sensors[ch].delay_s + extra_delay_s);
    s.a(i, i) = p.a;
    s.b(i, i) = p.b;
    s.c(i, i) = p.c;
    s.d(i, i) = p.d;
    s.state_names.push_back("pade_" + std::string(models::sensor_channel_name(ch)));
    s.input_names.push_back(sensor_output_name(ch));
    s.output_names.push_back(measured_name(ch));
  }
  s.validate();
  return s;
}

StateSpace law_block(const fcs::ContinuousLaw& law) {
  StateSpace s;
  s.a = law.a;
  s.b = law.b;
  s.c = law.c;
  s.d = law.d;
  s.state_names = law.state_names;
  s.input_names = law.input_names;
  s.output_names = law.output_names;
  s.validate();
  return s;
}

StateSpace analysis_loop(const StateSpace& plant, const fcs::ContinuousLaw& law,
                         const models::SensorSuite& sensors, const LoopOptions& options) {
  namespace ch = loop_channel;
  HALE_DEMAND(std::abs(options.wind_direction_e.norm() - 1.0) < 1e-9, "unit wind direction");
  const StateSpace k = law_block(law);
  Interconnection ic;
  ic.add_block("plant", plant);
  ic.add_block("delay", sensor_delay_block(sensors, options.extra_sensor_delay_s));
  ic.add_block("law", k);
  for (std::size_t c = 0; c < models::kSensorChannelCount; ++c) {
    const auto sc = static_cast<SensorChannel>(c);
    ic.connect("plant." + sensor_output_name(sc), "delay." + sensor_output_name(sc));
    ic.connect("delay." + measured_name(sc),
               "law." + k.input_names[static_cast<std::size_t>(law_input_of(sc))]);
  }
  for (int i = fcs::law_input::kMeasurementCount; i < fcs::law_input::kCount; ++i)
    ic.hold_zero("law." + k.input_names[static_cast<std::size_t>(i)]);
  const std::string law_elevator = "law." + k.output_names[fcs::law_output::kElevator];
  ic.connect("law." + k.output_names[fcs::law_output::kAileron], "plant.aileron_cmd_rad");
  ic.connect("law." + k.output_names[fcs::law_output::kRudder], "plant.rudder_cmd_rad");
  ic.connect("law." + k.output_names[fcs::law_output::kThrottle], "plant.throttle_cmd");

  switch (options.elevator) {
    case ElevatorLoop::kDiskLft: {
      // v = 2 u + w, u_p = u + w.
      Eigen::MatrixXd d(2, 2);
      d << 2.0, 1.0, 1.0, 1.0;
      ic.add_block("disk", static_gain(d, {"u_rad", "w_rad"}, {"v_rad", "u_p_rad"}));
      ic.connect(law_elevator, "disk.u_rad");
      ic.external_input(ch::kW, "disk.w_rad");
      ic.connect("disk.u_p_rad", "plant.elevator_cmd_rad");
      ic.external_output(ch::kV, "disk.v_rad");
      connect_parameters(ic, plant, options.parameters);
      break;
    }
    case ElevatorLoop::kClosed:
      HALE_DEMAND(options.parameters.empty(), "parameter channels only in the disk LFT loop");
      connect_parameters(ic, plant, {});
      ic.external_input(ch::kR, "plant.elevator_cmd_rad");
      ic.connect(law_elevator, "plant.elevator_cmd_rad", options.elevator_gain);
      ic.external_output(ch::kU, law_elevator);
      break;
    case ElevatorLoop::kBroken:
      HALE_DEMAND(options.parameters.empty(), "parameter channels only in the disk LFT loop");
      connect_parameters(ic, plant, {});
      ic.external_input(ch::kUp, "plant.elevator_cmd_rad");
      ic.external_output(ch::kU, law_elevator);
      break;
  }
  if (options.elevator != ElevatorLoop::kBroken) {
    const Eigen::Vector3d g = options.wind_scale * options.wind_direction_e;
    const std::string& d = options.wind_input_name;
    ic.external_input(d, "plant.wind_north_mps", g.x());
    ic.external_input(d, "plant.wind_east_mps", g.y());
    ic.external_input(d, "plant.wind_down_mps", g.z());
    ic.external_output(ch::kE, "plant.altitude_m");
  } else {
    for (const char* w : {"plant.wind_north_mps", "plant.wind_east_mps", "plant.wind_down_mps"})
      ic.hold_zero(w);
  }
  for (const auto& m : options.monitor_outputs) ic.external_output(m, "plant." + m);
  return ic.build();
}

StateSpace close_delta(const StateSpace& lft, const StateSpace& delta) {
  HALE_DEMAND(delta.nu() == 1 && delta.ny() == 1, "a SISO Delta");
  const int w = lft.input(loop_channel::kW);
  const int v = lft.output(loop_channel::kV);
  Interconnection ic;
  ic.add_block("loop", lft);
  ic.add_block("delta", delta);
  ic.connect(std::string("loop.") + loop_channel::kV, "delta." + delta.input_names[0]);
  ic.connect("delta." + delta.output_names[0], std::string("loop.") + loop_channel::kW);
  for (int j = 0; j < lft.nu(); ++j) {
    const auto& name = lft.input_names[static_cast<std::size_t>(j)];
    if (j != w) ic.external_input(name, "loop." + name);
  }
  for (int i = 0; i < lft.ny(); ++i) {
    const auto& name = lft.output_names[static_cast<std::size_t>(i)];
    if (i != v) ic.external_output(name, "loop." + name);
  }
  StateSpace closed = ic.build();
  // The loop's states come first (block order): keep their names, as close_constant_delta did.
  std::copy(lft.state_names.begin(), lft.state_names.end(), closed.state_names.begin());
  return closed;
}

StateSpace close_parameter_channels(const StateSpace& lft,
                                    const std::vector<ParameterChannel>& channels,
                                    const std::vector<double>& deltas) {
  HALE_DEMAND(channels.size() == deltas.size(), "one delta per parameter channel");
  std::vector<std::string> w_names, v_names;
  std::vector<double> gains;
  for (std::size_t k = 0; k < channels.size(); ++k) {
    HALE_DEMAND(std::abs(deltas[k]) <= 1.0, "|delta| <= 1 for a parameter channel");
    for (const auto& w : parameter_w_names(channels[k])) w_names.push_back(w);
    for (const auto& v : parameter_v_names(channels[k])) v_names.push_back(v);
    gains.insert(gains.end(), static_cast<std::size_t>(factor_channel_count(channels[k].factor)),
                 deltas[k]);
  }
  Interconnection ic;
  ic.add_block("loop", lft);
  for (std::size_t i = 0; i < w_names.size(); ++i)
    ic.connect("loop." + v_names[i], "loop." + w_names[i], gains[i]);
  for (const auto& name : lft.input_names)
    if (std::find(w_names.begin(), w_names.end(), name) == w_names.end())
      ic.external_input(name, "loop." + name);
  for (const auto& name : lft.output_names)
    if (std::find(v_names.begin(), v_names.end(), name) == v_names.end())
      ic.external_output(name, "loop." + name);
  StateSpace closed = ic.build();
  std::copy(lft.state_names.begin(), lft.state_names.end(), closed.state_names.begin());
  return closed;
}

StateSpace close_constant_delta(const StateSpace& lft, double delta) {
  HALE_DEMAND(std::abs(delta) < 1.0, "|delta| < 1 for a well-posed disk perturbation");
  return close_delta(lft,
                     static_gain(Eigen::MatrixXd::Constant(1, 1, delta), {"v_rad"}, {"w_rad"}));
}

}  // namespace hale::linearize
