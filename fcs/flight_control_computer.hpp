#pragma once
// The flight-control computer: one run's state of the discrete-time flight-control software.
// The laws (ControlLaws) are immutable and shared; this object holds the filter and integrator
// states, the command shapers and the last outputs. It is cheap to copy, allocates nothing in
// step(), and reads nothing but sensor outputs and pilot commands.
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "fcs/control_laws.hpp"
#include "fcs/mode.hpp"
#include "fcs/signals.hpp"

namespace hale::fcs {

// Internal signals recorded in a time history: index, name and unit.
enum class Signal : int {
  kThetaCmd,            // attitude command after limits and rate limit [rad]
  kPhiCmd,              // bank command after limits and rate limit [rad]
  kVeasRef,             // rate-limited speed reference [m/s]
  kClimbRateRef,        // rate-limited climb-rate reference [m/s]
  kPitchIntegrator,     // I_theta [rad]
  kSpeedIntegrator,     // I_v [rad]
  kClimbIntegrator,     // I_hdot [1]
  kRollIntegrator,      // I_phi [rad]
  kMode,                // 0 manual, 1 augmented, 2 flight path, 3 managed
  kHeld,                // 1 while held on the trailer
  kElevatorSaturation,  // -1 / +1 command below / above what the envelope allowed, else 0
  kAileronSaturation,
  kRudderSaturation,
  kThrottleSaturation,
  kThetaCmdSaturation,  // -1 / +1 attitude command limited from below / above
  kInputFault,          // 1 when a non-finite measurement or command was rejected
  kCount
};
inline constexpr int kSignalCount = static_cast<int>(Signal::kCount);

struct SignalInfo {
  std::string_view name;
  std::string_view unit;
};

class FlightControlComputer {
 public:
  // `laws` must outlive the computer (it is the shared, immutable model).
  explicit FlightControlComputer(const ControlLaws& laws);

  // Bumpless start at a trim point: filters at rest on the measurements, integrators set so that
  // the first outputs equal `trim` (on the trailer: `pilot.held` keeps them there).
  void initialize(const Measurements& meas, const PilotInput& pilot, const SurfaceCommands& trim);

  // Executes one sample. Mode changes and the release from hold are bumpless. A non-finite
  // measurement or command is rejected: the last commands are held, the states are left as they
  // were, and input_fault() (Signal::kInputFault) reports it.
  SurfaceCommands step(const Measurements& meas, const PilotInput& pilot);

  [[nodiscard]] const std::array<double, kSignalCount>& signals() const { return signals_; }
  [[nodiscard]] double signal(Signal s) const { return signals_[static_cast<int>(s)]; }
  static std::span<const SignalInfo> signal_info();

  [[nodiscard]] Mode mode() const { return mode_; }
  [[nodiscard]] const SurfaceCommands& last_commands() const { return last_; }
  [[nodiscard]] std::int64_t sample_count() const { return samples_; }
  [[nodiscard]] bool input_fault() const { return input_fault_; }
  [[nodiscard]] const ControlLaws& laws() const { return *laws_; }

 private:
  // Which law drives a channel; a change of regime is an engagement event (bumpless transfer).
  enum class Regime : std::int8_t { kNone, kHeld, kManual, kAugmented, kPath, kClimb, kActive };

  // The working values of one sample, handed from one step of step() to the next.
  struct Filtered {  // the sensor filters' outputs
    double veas_mps, climb_rate_mps, pitch_rate_radps, roll_rate_radps, yaw_rate_washed_radps;
  };
  struct Regimes {  // what each channel does this sample
    Regime pitch, throttle, lateral;
  };
  struct Errors {  // the loop errors and the attitude command's limiting
    double climb_rate_mps = 0.0, veas_mps = 0.0, theta_rad = 0.0, phi_rad = 0.0;
    double q_ref_radps = 0.0, theta_cmd_saturation = 0.0;
  };
  struct Laws {  // each channel's law before the output stage
    double elevator_rad, aileron_rad, rudder_rad, throttle;
  };
  struct Saturations {  // -1 / 0 / +1 of the output stage, per channel
    double elevator = 0.0, aileron = 0.0, rudder = 0.0, throttle = 0.0;
  };

  Filtered filter_sensors(const Measurements& meas);
  static Regimes regimes_of(const PilotInput& pilot, const FlightPathCommand& path);
  void track_unengaged_shapers(const Regimes& r, const Measurements& meas, const Filtered& f);
  Errors autopilot(const Regimes& r, const PilotInput& pilot, const FlightPathCommand& path,
                   const Measurements& meas, const Filtered& f);
  double elevator_law(const Regimes& r, const PilotInput& pilot, const Errors& e,
                      const Filtered& f);
  double throttle_law(const Regimes& r, const PilotInput& pilot, const Errors& e);
  void lateral_laws(const Regimes& r, const PilotInput& pilot, const Errors& e, const Filtered& f,
                    Laws& laws);
  static bool pitch_closed(Regime r) { return r == Regime::kAugmented || r == Regime::kPath; }
  // Bumpless transfer: what remains of the step from the last command to the law is faded out,
  // except into a held surface.
  static double faded(Regime r, double last, double law) {
    return r == Regime::kHeld ? 0.0 : last - law;
  }
  SurfaceCommands output_stage(const Laws& laws, Saturations& sat) const;
  void integrate(const Regimes& r, const Errors& e, const Saturations& sat);
  void end_sample(const SurfaceCommands& out, const Regimes& r, const PilotInput& pilot,
                  const Errors& e, const Saturations& sat);

  const ControlLaws* laws_;
  // Filter states.
  Eigen::Vector2d x_veas_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d x_climb_rate_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d x_pitch_rate_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d x_roll_rate_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d x_yaw_rate_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d x_washout_ = Eigen::Vector2d::Zero();
  // Integrator values (Tustin: output = value + T/2 * rate).
  double i_theta_ = 0.0;
  double i_v_ = 0.0;
  double i_hdot_ = 0.0;
  double i_phi_ = 0.0;
  // Command shapers.
  double theta_cmd_ = 0.0;
  double q_ref_prev_ = 0.0;
  double phi_cmd_ = 0.0;
  double veas_ref_ = 0.0;
  double climb_rate_ref_ = 0.0;
  double rudder_trim_ = 0.0;
  // Transition offsets that decay after an engagement the integrators could not absorb.
  SurfaceCommands fade_;
  double fade_decay_ = 0.0;  // per-sample factor exp(-T / fade_time_constant_s)
  SurfaceCommands trim_;
  SurfaceCommands last_;
  Regime pitch_regime_ = Regime::kNone;
  Regime throttle_regime_ = Regime::kNone;
  Regime lateral_regime_ = Regime::kNone;
  Mode mode_ = Mode::kManual;
  bool held_ = false;
  bool input_fault_ = false;
  std::int64_t samples_ = 0;
  std::array<double, kSignalCount> signals_{};
};

}  // namespace hale::fcs
