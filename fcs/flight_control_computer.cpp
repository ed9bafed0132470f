#include "fcs/flight_control_computer.hpp"

#include <algorithm>
#include <cmath>

namespace hale::fcs {
namespace {

double clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

double rate_limit(double target, double previous, double max_step) {
  return clamp(target, previous - max_step, previous + max_step);
}

// -1 / +1 when the demand lay below / above what was achieved, 0 when it passed unchanged. The
// limiters return the demand itself when inactive, so the comparison is exact.
double excess_sign(double demand, double achieved) {
  return demand > achieved ? 1.0 : (demand < achieved ? -1.0 : 0.0);
}

// Position limit, then rate limit against the previous command.
double shape(double demand, double previous, const CommandLimits& lim, double period_s,
             double& saturation) {
  const double out =
      rate_limit(clamp(demand, lim.min, lim.max), previous, lim.rate_max_per_s * period_s);
  saturation = excess_sign(demand, out);
  return out;
}

bool finite(const Measurements& m) {
  return std::isfinite(m.veas_mps) && std::isfinite(m.pitch_rad) &&
         std::isfinite(m.pitch_rate_radps) && std::isfinite(m.altitude_m) &&
         std::isfinite(m.climb_rate_mps) && std::isfinite(m.roll_rad) &&
         std::isfinite(m.roll_rate_radps) && std::isfinite(m.yaw_rate_radps);
}

bool finite(const PilotInput& p) {
  return std::isfinite(p.throttle) && std::isfinite(p.veas_ref_mps) &&
         std::isfinite(p.climb_rate_ref_mps) && std::isfinite(p.pitch_attitude_cmd_rad) &&
         std::isfinite(p.pitch_rate_cmd_radps) && std::isfinite(p.roll_cmd_rad) &&
         std::isfinite(p.elevator_rad) && std::isfinite(p.aileron_rad) &&
         std::isfinite(p.rudder_rad) && std::isfinite(p.managed.veas_mps) &&
         std::isfinite(p.managed.climb_rate_mps);
}

// Anti-windup by conditional integration: an increment whose effect on a saturated command
// (effect = increment times the sign of its influence) points further into the saturation is
// dropped.
bool winds_up(bool enabled, double effect, double saturation) {
  return enabled && effect * saturation > 0.0;
}

// One integrator step, within its limits, unless anti-windup drops it.
void accumulate(double& integrator, double increment, double lo, double hi, bool dropped) {
  if (!dropped) integrator = clamp(integrator + increment, lo, hi);
}

constexpr std::array<SignalInfo, kSignalCount> kSignalInfo = {{
    {"theta_cmd_rad", "rad"},
    {"phi_cmd_rad", "rad"},
    {"veas_ref_mps", "m/s"},
    {"climb_rate_ref_mps", "m/s"},
    {"pitch_integrator_rad", "rad"},
    {"speed_integrator_rad", "rad"},
    {"climb_integrator", "1"},
    {"roll_integrator_rad", "rad"},
    {"mode", "0 manual, 1 augmented, 2 flight_path, 3 managed"},
    {"held", "1 held"},
    {"elevator_saturation", "-1 below, +1 above limit"},
    {"aileron_saturation", "-1 below, +1 above limit"},
    {"rudder_saturation", "-1 below, +1 above limit"},
    {"throttle_saturation", "-1 below, +1 above limit"},
    {"theta_cmd_saturation", "-1 below, +1 above limit"},
    {"input_fault", "1 rejected"},
}};

}  // namespace

FlightControlComputer::FlightControlComputer(const ControlLaws& laws)
    : laws_(&laws), fade_decay_(std::exp(-laws.sample_period_s / laws.fade_time_constant_s)) {}

std::span<const SignalInfo> FlightControlComputer::signal_info() { return kSignalInfo; }

void FlightControlComputer::initialize(const Measurements& meas, const PilotInput& pilot,
                                       const SurfaceCommands& trim) {
  const DiscreteFilters& f = laws_->discrete;
  x_veas_ = f.veas.steady_state(meas.veas_mps);
  x_climb_rate_ = f.climb_rate.steady_state(meas.climb_rate_mps);
  x_pitch_rate_ = f.pitch_rate.steady_state(meas.pitch_rate_radps);
  x_roll_rate_ = f.roll_rate.steady_state(meas.roll_rate_radps);
  x_yaw_rate_ = f.yaw_rate.steady_state(meas.yaw_rate_radps);
  x_washout_ = f.washout.steady_state(meas.yaw_rate_radps);
  i_theta_ = i_v_ = i_hdot_ = i_phi_ = 0.0;
  theta_cmd_ = meas.pitch_rad;
  q_ref_prev_ = 0.0;
  phi_cmd_ = meas.roll_rad;
  veas_ref_ = meas.veas_mps;
  climb_rate_ref_ = meas.climb_rate_mps;
  rudder_trim_ = trim.rudder_rad;
  fade_ = {};
  trim_ = trim;
  last_ = trim;
  // No regime yet: the first step engages every channel with output continuity to `trim`.
  pitch_regime_ = throttle_regime_ = lateral_regime_ = Regime::kNone;
  mode_ = pilot.mode;
  held_ = pilot.held;
  input_fault_ = false;
  samples_ = 0;
  signals_.fill(0.0);
}

// One sample: filters, regimes, the autopilot, the three channels' laws (each with its bumpless
// transfer), the output stage, the integrators, and the recorded signals.
SurfaceCommands FlightControlComputer::step(const Measurements& meas, const PilotInput& pilot) {
  ++samples_;
  if (!finite(meas) || !finite(pilot)) {
    input_fault_ = true;
    signals_[static_cast<int>(Signal::kInputFault)] = 1.0;
    return last_;
  }
  input_fault_ = false;
  // Sensor filters run in every mode, so that any engagement starts from settled signals.
  const Filtered f = filter_sensors(meas);
  const FlightPathCommand path =
      pilot.mode == Mode::kManaged
          ? pilot.managed
          : FlightPathCommand{pilot.veas_ref_mps, pilot.climb_rate_ref_mps, pilot.climb_rate_given};
  const Regimes r = regimes_of(pilot, path);
  track_unengaged_shapers(r, meas, f);
  const Errors e = autopilot(r, pilot, path, meas, f);
  Laws laws{};
  laws.elevator_rad = elevator_law(r, pilot, e, f);
  laws.throttle = throttle_law(r, pilot, e);
  lateral_laws(r, pilot, e, f, laws);
  Saturations sat;
  const SurfaceCommands out = output_stage(laws, sat);
  integrate(r, e, sat);
  end_sample(out, r, pilot, e, sat);
  return out;
}

FlightControlComputer::Filtered FlightControlComputer::filter_sensors(const Measurements& meas) {
  const DiscreteFilters& d = laws_->discrete;
  Filtered f{};
  f.veas_mps = d.veas.step(x_veas_, meas.veas_mps);
  f.climb_rate_mps = d.climb_rate.step(x_climb_rate_, meas.climb_rate_mps);
  f.pitch_rate_radps = d.pitch_rate.step(x_pitch_rate_, meas.pitch_rate_radps);
  f.roll_rate_radps = d.roll_rate.step(x_roll_rate_, meas.roll_rate_radps);
  const double yaw_rate_radps = d.yaw_rate.step(x_yaw_rate_, meas.yaw_rate_radps);
  f.yaw_rate_washed_radps = d.washout.step(x_washout_, yaw_rate_radps);
  return f;
}

FlightControlComputer::Regimes FlightControlComputer::regimes_of(const PilotInput& pilot,
                                                                 const FlightPathCommand& path) {
  const bool autopilot = is_autopilot(pilot.mode);
  Regimes r{};
  r.pitch = pilot.held                       ? Regime::kHeld
            : pilot.mode == Mode::kManual    ? Regime::kManual
            : pilot.mode == Mode::kAugmented ? Regime::kAugmented
                                             : Regime::kPath;
  r.throttle = pilot.held                             ? Regime::kHeld
               : (autopilot && path.climb_rate_given) ? Regime::kClimb
                                                      : Regime::kManual;
  r.lateral = pilot.held                    ? Regime::kHeld
              : pilot.mode == Mode::kManual ? Regime::kManual
                                            : Regime::kActive;
  return r;
}

// Command shapers not in use track the measurements, so that an engagement starts from the
// present state; the speed integrator starts empty on every entry into the autopilot.
void FlightControlComputer::track_unengaged_shapers(const Regimes& r, const Measurements& meas,
                                                    const Filtered& f) {
  if (!pitch_closed(r.pitch) || !pitch_closed(pitch_regime_)) {
    theta_cmd_ = meas.pitch_rad;
    q_ref_prev_ = 0.0;
  }
  if (r.pitch != Regime::kPath || pitch_regime_ != Regime::kPath) {
    veas_ref_ = f.veas_mps;
    i_v_ = 0.0;
  }
  if (r.throttle != Regime::kClimb || throttle_regime_ != Regime::kClimb)
    climb_rate_ref_ = f.climb_rate_mps;
  if (r.lateral != Regime::kActive || lateral_regime_ != Regime::kActive) phi_cmd_ = meas.roll_rad;
}

// The autopilot (climb-rate error, speed loop -> attitude command) or the augmented mode's rate
// command, then the attitude and bank errors of the inner loops.
FlightControlComputer::Errors FlightControlComputer::autopilot(const Regimes& r,
                                                               const PilotInput& pilot,
                                                               const FlightPathCommand& path,
                                                               const Measurements& meas,
                                                               const Filtered& f) {
  const ControlLaws& L = *laws_;
  const double period_s = L.sample_period_s;
  Errors e;
  if (r.throttle == Regime::kClimb) {
    climb_rate_ref_ = rate_limit(path.climb_rate_mps, climb_rate_ref_,
                                 L.climb.climb_rate_ref_rate_max_mps2 * period_s);
    e.climb_rate_mps = climb_rate_ref_ - f.climb_rate_mps;
  }
  const CommandLimits& tc = L.pitch.theta_cmd;
  if (r.pitch == Regime::kPath) {
    veas_ref_ = rate_limit(path.veas_mps, veas_ref_, L.speed.veas_ref_rate_max_mps2 * period_s);
    e.veas_mps = f.veas_mps - veas_ref_;  // fly faster -> pitch up
    const double theta_raw = pilot.pitch_attitude_cmd_rad + L.speed.k_v_rad_per_mps * e.veas_mps +
                             i_v_ + 0.5 * period_s * L.speed.k_v_i_rad_per_m * e.veas_mps +
                             L.climb.k_theta_rad_per_mps * e.climb_rate_mps;
    const double next =
        rate_limit(clamp(theta_raw, tc.min, tc.max), theta_cmd_, tc.rate_max_per_s * period_s);
    e.theta_cmd_saturation = excess_sign(theta_raw, next);
    theta_cmd_ = next;
  } else if (r.pitch == Regime::kAugmented) {
    // Rate command: theta_cmd integrates the (limited) pitch-rate command, attitude hold at zero.
    const double q_cmd = clamp(pilot.pitch_rate_cmd_radps, -tc.rate_max_per_s, tc.rate_max_per_s);
    const double next = theta_cmd_ + 0.5 * period_s * (q_cmd + q_ref_prev_);
    theta_cmd_ = clamp(next, tc.min, tc.max);
    e.theta_cmd_saturation = excess_sign(next, theta_cmd_);
    // At an attitude limit the rate feed-forward must stop pushing outwards too.
    e.q_ref_radps = (e.theta_cmd_saturation * q_cmd > 0.0) ? 0.0 : q_cmd;
    q_ref_prev_ = e.q_ref_radps;
  }
  e.theta_rad = theta_cmd_ - meas.pitch_rad;
  if (r.lateral == Regime::kActive) {
    const CommandLimits& pc = L.roll.phi_cmd;
    phi_cmd_ = rate_limit(clamp(pilot.roll_cmd_rad, pc.min, pc.max), phi_cmd_,
                          pc.rate_max_per_s * period_s);
    e.phi_rad = phi_cmd_ - meas.roll_rad;
  }
  return e;
}

// Inner loop: rate command / attitude hold through the elevator.
double FlightControlComputer::elevator_law(const Regimes& r, const PilotInput& pilot,
                                           const Errors& e, const Filtered& f) {
  const ControlLaws& L = *laws_;
  const auto law = [&] {
    const double u_pitch = L.pitch.k_theta * e.theta_rad + i_theta_ +
                           0.5 * L.sample_period_s * L.pitch.k_theta_i_per_s * e.theta_rad +
                           L.pitch.k_q_s * (e.q_ref_radps - f.pitch_rate_radps);
    return -u_pitch;  // positive elevator pitches nose down
  };
  double value = r.pitch == Regime::kHeld     ? trim_.elevator_rad
                 : r.pitch == Regime::kManual ? pilot.elevator_rad
                                              : law();
  if (r.pitch != pitch_regime_) {
    if (pitch_closed(r.pitch)) {
      const double lim = L.pitch.integrator_limit_rad;
      i_theta_ = clamp(i_theta_ + value - last_.elevator_rad, -lim, lim);
      value = law();
    }
    fade_.elevator_rad = faded(r.pitch, last_.elevator_rad, value);
  }
  return value;
}

// Thrust: manual, or the climb-rate loop.
double FlightControlComputer::throttle_law(const Regimes& r, const PilotInput& pilot,
                                           const Errors& e) {
  const ControlLaws& L = *laws_;
  const auto law = [&] {
    return L.climb.k_hdot_per_mps * e.climb_rate_mps + i_hdot_ +
           0.5 * L.sample_period_s * L.climb.k_hdot_i_per_m * e.climb_rate_mps;
  };
  double value = r.throttle == Regime::kHeld     ? trim_.throttle
                 : r.throttle == Regime::kManual ? pilot.throttle
                                                 : law();
  if (r.throttle != throttle_regime_) {
    if (r.throttle == Regime::kClimb) {
      // +I_hdot raises the throttle: the integrator takes up last - law.
      i_hdot_ = clamp(i_hdot_ + last_.throttle - value, L.throttle.min, L.throttle.max);
      value = law();
    }
    fade_.throttle = faded(r.throttle, last_.throttle, value);
  }
  return value;
}

// Lateral: roll-attitude hold through the ailerons, yaw damper through the rudder.
void FlightControlComputer::lateral_laws(const Regimes& r, const PilotInput& pilot, const Errors& e,
                                         const Filtered& f, Laws& laws) {
  const ControlLaws& L = *laws_;
  const auto roll_law = [&] {
    const double u_roll = L.roll.k_phi * e.phi_rad + i_phi_ +
                          0.5 * L.sample_period_s * L.roll.k_phi_i_per_s * e.phi_rad -
                          L.roll.k_p_s * f.roll_rate_radps;
    return -u_roll;  // positive aileron rolls left wing down
  };
  laws.aileron_rad = r.lateral == Regime::kHeld     ? trim_.aileron_rad
                     : r.lateral == Regime::kManual ? pilot.aileron_rad
                                                    : roll_law();
  // Positive rudder yaws nose right, so the damper commands it against the (washed-out) yaw rate.
  const double damper_rad = rudder_trim_ - L.yaw_damper.k_r_s * f.yaw_rate_washed_radps;
  laws.rudder_rad = r.lateral == Regime::kHeld     ? trim_.rudder_rad
                    : r.lateral == Regime::kManual ? pilot.rudder_rad
                                                   : damper_rad;
  if (r.lateral != lateral_regime_) {
    if (r.lateral == Regime::kActive) {
      const double lim = L.roll.integrator_limit_rad;
      i_phi_ = clamp(i_phi_ + laws.aileron_rad - last_.aileron_rad, -lim, lim);
      laws.aileron_rad = roll_law();
    }
    fade_.aileron_rad = faded(r.lateral, last_.aileron_rad, laws.aileron_rad);
    fade_.rudder_rad = faded(r.lateral, last_.rudder_rad, laws.rudder_rad);
  }
}

// The surface envelope (position, then rate) in every mode, applied to law plus fade.
SurfaceCommands FlightControlComputer::output_stage(const Laws& laws, Saturations& sat) const {
  const ControlLaws& L = *laws_;
  const double period_s = L.sample_period_s;
  SurfaceCommands out;
  out.elevator_rad = shape(laws.elevator_rad + fade_.elevator_rad, last_.elevator_rad, L.elevator,
                           period_s, sat.elevator);
  out.aileron_rad = shape(laws.aileron_rad + fade_.aileron_rad, last_.aileron_rad, L.aileron,
                          period_s, sat.aileron);
  out.rudder_rad =
      shape(laws.rudder_rad + fade_.rudder_rad, last_.rudder_rad, L.rudder, period_s, sat.rudder);
  out.throttle =
      shape(laws.throttle + fade_.throttle, last_.throttle, L.throttle, period_s, sat.throttle);
  return out;
}

// The integrators, each in its own regime only, with anti-windup (winds_up: the sign is that of
// the increment's effect on the command it drives).
void FlightControlComputer::integrate(const Regimes& r, const Errors& e, const Saturations& sat) {
  const ControlLaws& L = *laws_;
  const double period_s = L.sample_period_s;
  const bool aw = L.anti_windup;
  if (pitch_closed(r.pitch)) {
    const double d = period_s * L.pitch.k_theta_i_per_s * e.theta_rad;
    const double lim = L.pitch.integrator_limit_rad;
    accumulate(i_theta_, d, -lim, lim, winds_up(aw, -d, sat.elevator));  // +I_theta: elevator down
  }
  if (r.pitch == Regime::kPath) {
    const double d = period_s * L.speed.k_v_i_rad_per_m * e.veas_mps;
    const double lim = L.speed.integrator_limit_rad;
    // +I_v raises theta_cmd and through the inner loop lowers the elevator.
    accumulate(i_v_, d, -lim, lim,
               winds_up(aw, d, e.theta_cmd_saturation) || winds_up(aw, -d, sat.elevator));
  }
  if (r.throttle == Regime::kClimb) {
    const double d = period_s * L.climb.k_hdot_i_per_m * e.climb_rate_mps;
    accumulate(i_hdot_, d, L.throttle.min, L.throttle.max, winds_up(aw, d, sat.throttle));
  }
  if (r.lateral == Regime::kActive) {
    const double d = period_s * L.roll.k_phi_i_per_s * e.phi_rad;
    const double lim = L.roll.integrator_limit_rad;
    accumulate(i_phi_, d, -lim, lim, winds_up(aw, -d, sat.aileron));
  }
}

// Fades decay, the sample's outputs and regimes become the last ones, and the signals are
// recorded.
void FlightControlComputer::end_sample(const SurfaceCommands& out, const Regimes& r,
                                       const PilotInput& pilot, const Errors& e,
                                       const Saturations& sat) {
  fade_.elevator_rad *= fade_decay_;
  fade_.aileron_rad *= fade_decay_;
  fade_.rudder_rad *= fade_decay_;
  fade_.throttle *= fade_decay_;
  last_ = out;
  pitch_regime_ = r.pitch;
  throttle_regime_ = r.throttle;
  lateral_regime_ = r.lateral;
  mode_ = pilot.mode;
  held_ = pilot.held;

  auto set = [this](Signal s, double v) { signals_[static_cast<int>(s)] = v; };
  set(Signal::kThetaCmd, theta_cmd_);
  set(Signal::kPhiCmd, phi_cmd_);
  set(Signal::kVeasRef, veas_ref_);
  set(Signal::kClimbRateRef, climb_rate_ref_);
  set(Signal::kPitchIntegrator, i_theta_);
  set(Signal::kSpeedIntegrator, i_v_);
  set(Signal::kClimbIntegrator, i_hdot_);
  set(Signal::kRollIntegrator, i_phi_);
  set(Signal::kMode, static_cast<double>(static_cast<int>(mode_)));
  set(Signal::kHeld, held_ ? 1.0 : 0.0);
  set(Signal::kElevatorSaturation, sat.elevator);
  set(Signal::kAileronSaturation, sat.aileron);
  set(Signal::kRudderSaturation, sat.rudder);
  set(Signal::kThrottleSaturation, sat.throttle);
  set(Signal::kThetaCmdSaturation, e.theta_cmd_saturation);
  set(Signal::kInputFault, 0.0);
}

}  // namespace hale::fcs
