#include "sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include "common/error.hpp"
#include "common/timing.hpp"
#include "fcs/flight_control_computer.hpp"
#include "models/sensor.hpp"
#include "models/turbulence.hpp"
#include "sim/load_recovery.hpp"

namespace hale::sim {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
using models::Control;
using models::SensorChannel;
constexpr auto kElevator = static_cast<std::size_t>(Control::kElevator);

fcs::Measurements to_measurements(const models::SensorSample& s) {
  const auto at = [&](SensorChannel c) { return s[static_cast<std::size_t>(c)]; };
  fcs::Measurements m;
  m.veas_mps = at(SensorChannel::kVeas);
  m.pitch_rad = at(SensorChannel::kPitch);
  m.pitch_rate_radps = at(SensorChannel::kPitchRate);
  m.altitude_m = at(SensorChannel::kAltitude);
  m.climb_rate_mps = at(SensorChannel::kClimbRate);
  m.roll_rad = at(SensorChannel::kRoll);
  m.roll_rate_radps = at(SensorChannel::kRollRate);
  m.yaw_rate_radps = at(SensorChannel::kYawRate);
  return m;
}

long to_tick(double time_s, double dt) { return std::lround(time_s / dt); }

// What one recorded sample is computed from.
struct RecordedSample {
  double t = 0.0;
  const Eigen::VectorXd* x = nullptr;
  const ControlInputs* u = nullptr;  // the commands the FCS holds
  const EvaluationRecord* rec = nullptr;
  const StateLayout* layout = nullptr;
  Eigen::Vector3d v_e = Eigen::Vector3d::Zero();   // earth-axes velocity
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();  // earth axes
  double tip_deflection_m = 0.0;
  bool on_trailer = false;
  [[nodiscard]] double state(Eigen::Index i) const { return (*x)(i); }
  [[nodiscard]] double deg(Eigen::Index i) const { return (*x)(i)*kRadToDeg; }
  [[nodiscard]] double actuator_deg(Control c) const { return deg(layout->actuator(c)); }
};

// The fixed output channels: each name with how its value is computed, in one list.
struct FixedChannel {
  const char* name;
  double (*value)(const RecordedSample&);
};
constexpr FixedChannel kFixedChannels[] = {
    {"time_s", [](const RecordedSample& s) { return s.t; }},
    {"x_e_m", [](const RecordedSample& s) { return s.state(0); }},
    {"altitude_m", [](const RecordedSample& s) { return -s.state(2); }},
    {"veas_mps", [](const RecordedSample& s) { return s.rec->veas_mps; }},
    {"tas_mps", [](const RecordedSample& s) { return s.rec->tas_mps; }},
    {"alpha_deg", [](const RecordedSample& s) { return s.rec->alpha_rad * kRadToDeg; }},
    {"beta_deg", [](const RecordedSample& s) { return s.rec->beta_rad * kRadToDeg; }},
    {"pitch_deg", [](const RecordedSample& s) { return s.deg(StateLayout::kEuler + 1); }},
    {"roll_deg", [](const RecordedSample& s) { return s.deg(StateLayout::kEuler); }},
    {"yaw_deg", [](const RecordedSample& s) { return s.deg(StateLayout::kEuler + 2); }},
    {"pitch_rate_dps", [](const RecordedSample& s) { return s.deg(StateLayout::kRate + 1); }},
    {"roll_rate_dps", [](const RecordedSample& s) { return s.deg(StateLayout::kRate); }},
    {"yaw_rate_dps", [](const RecordedSample& s) { return s.deg(StateLayout::kRate + 2); }},
    {"flight_path_deg",
     [](const RecordedSample& s) {
       return std::atan2(-s.v_e.z(), std::hypot(s.v_e.x(), s.v_e.y())) * kRadToDeg;
     }},
    {"climb_rate_mps", [](const RecordedSample& s) { return -s.v_e.z(); }},
    {"elevator_deg", [](const RecordedSample& s) { return s.actuator_deg(Control::kElevator); }},
    {"aileron_deg", [](const RecordedSample& s) { return s.actuator_deg(Control::kAileron); }},
    {"rudder_deg", [](const RecordedSample& s) { return s.actuator_deg(Control::kRudder); }},
    {"elevator_cmd_deg",
     [](const RecordedSample& s) { return s.u->surface_commands_rad[0] * kRadToDeg; }},
    {"aileron_cmd_deg",
     [](const RecordedSample& s) { return s.u->surface_commands_rad[1] * kRadToDeg; }},
    {"rudder_cmd_deg",
     [](const RecordedSample& s) { return s.u->surface_commands_rad[2] * kRadToDeg; }},
    {"throttle", [](const RecordedSample& s) { return s.u->throttle; }},
    {"motor_speed_rps", [](const RecordedSample& s) { return s.state(s.layout->motor()); }},
    {"thrust_n", [](const RecordedSample& s) { return s.rec->thrust_n; }},
    {"shaft_power_w", [](const RecordedSample& s) { return s.rec->shaft_power_w; }},
    {"tip_deflection_m", [](const RecordedSample& s) { return s.tip_deflection_m; }},
    {"wing_cl", [](const RecordedSample& s) { return s.rec->aero.wing_cl; }},
    {"wind_north_mps", [](const RecordedSample& s) { return s.wind.x(); }},
    {"wind_east_mps", [](const RecordedSample& s) { return s.wind.y(); }},
    {"wind_down_mps", [](const RecordedSample& s) { return s.wind.z(); }},
    {"on_trailer", [](const RecordedSample& s) { return s.on_trailer ? 1.0 : 0.0; }},
};

// The output channels and how each is computed from the current state: the fixed channels, then
// the wing loads at the load stations, the measured sensor signals, the FCS's signals, the modal
// coordinates and (last, so that the other columns keep their places) the disk's input.
class Recorder {
 public:
  Recorder(const Dynamics& d, bool with_fcs, bool with_disk)
      : d_(d), with_fcs_(with_fcs), with_disk_(with_disk) {
    for (const FixedChannel& c : kFixedChannels) names_.emplace_back(c.name);
    for (const auto& cut : d.aircraft().load_stations) {
      std::ostringstream y;
      y << cut.y_m;
      names_.push_back("bending_moment_y" + y.str() + "_nm");
      names_.push_back("shear_y" + y.str() + "_n");
      names_.push_back("torsion_y" + y.str() + "_nm");
    }
    for (std::size_t c = 0; c < models::kSensorChannelCount; ++c)
      names_.push_back(
          "measured_" + std::string(models::sensor_channel_name(static_cast<SensorChannel>(c))) +
          "_" + std::string(models::sensor_channel_unit(static_cast<SensorChannel>(c))));
    if (with_fcs_)
      for (const auto& s : fcs::FlightControlComputer::signal_info())
        names_.push_back("fcs_" + std::string(s.name));  // FCS signal names carry their units
    for (int i = 0; i < d.layout().n_modes(); ++i) names_.push_back("eta" + std::to_string(i + 1));
    if (with_disk_) names_.emplace_back("elevator_disk_input_deg");
    xdot_ = Eigen::VectorXd::Zero(d.layout().size());
  }

  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }

  // u: the commands the FCS holds; applied: what the actuators receive (u but for the elevator
  // disk's perturbation).
  void record(double t, const Eigen::VectorXd& x, const ControlInputs& u,
              const ControlInputs& applied, DynamicsContext& ctx,
              const models::SensorSample& measured, const fcs::FlightControlComputer* fcc) {
    d_.derivative(t, x, applied, ctx, xdot_);
    const auto& layout = d_.layout();
    RecordedSample s;
    s.t = t;
    s.x = &x;
    s.u = &u;
    s.rec = &ctx.record;
    s.layout = &layout;
    s.v_e = Dynamics::body_to_earth(x) * x.segment<3>(StateLayout::kVelocity);
    s.wind = ctx.wind.at(t, x.segment<3>(StateLayout::kPosition));
    s.tip_deflection_m = tip_deflection_m(d_.aircraft(), x.segment(layout.eta(), layout.n_modes()));
    s.on_trailer = ctx.on_trailer;
    std::vector<double> row;
    row.reserve(names_.size());
    for (const FixedChannel& c : kFixedChannels) row.push_back(c.value(s));
    for (const auto& l : recover_wing_loads(d_, x, xdot_, ctx)) {
      row.push_back(l.bending_moment_nm);
      row.push_back(l.shear_n);
      row.push_back(l.torsion_nm);
    }
    for (double m : measured) row.push_back(m);
    if (with_fcs_ && fcc != nullptr)
      for (double v : fcc->signals()) row.push_back(v);
    for (int i = 0; i < layout.n_modes(); ++i) row.push_back(x(layout.eta() + i));
    if (with_disk_) row.push_back(applied.surface_commands_rad[kElevator] * kRadToDeg);
    HALE_DEMAND(row.size() == names_.size(), "a recorded row has a value for every channel");
    rows_.push_back(std::move(row));
  }

  [[nodiscard]] Eigen::MatrixXd matrix() const {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows_.size()),
                      static_cast<Eigen::Index>(names_.size()));
    for (std::size_t r = 0; r < rows_.size(); ++r)
      for (std::size_t c = 0; c < names_.size(); ++c)
        m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows_[r][c];
    return m;
  }

 private:
  const Dynamics& d_;
  bool with_fcs_;
  bool with_disk_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> rows_;
  Eigen::VectorXd xdot_;
};

// The elevator disk element about the nominal command: over tick k it holds e_k = u_k - ref_k and
// the actuator receives ref_k + y(tau), tau into the sample.
class DiskAboutNominal {
 public:
  DiskAboutNominal(const ElevatorDisk& disk, std::shared_ptr<const std::vector<double>> reference)
      : element_(disk), reference_rad_(std::move(reference)) {
    HALE_DEMAND(reference_rad_ && !reference_rad_->empty(),
                "a nominal elevator command for the disk");
  }

  void begin_tick(long k, const ControlInputs& command) {
    const auto& r = *reference_rad_;
    ref_rad_ = r[std::min(static_cast<std::size_t>(k), r.size() - 1)];  // a short nominal: hold
    element_.begin_sample(command.surface_commands_rad[kElevator] - ref_rad_);
  }
  [[nodiscard]] ControlInputs applied(ControlInputs command, double tau_s) const noexcept {
    command.surface_commands_rad[kElevator] = ref_rad_ + element_.output(tau_s);
    return command;
  }
  void end_tick(double dt_s) noexcept { element_.end_sample(dt_s); }

 private:
  ElevatorDiskElement element_;
  std::shared_ptr<const std::vector<double>> reference_rad_;
  double ref_rad_ = 0.0;
};

std::optional<DiskAboutNominal> disk_of(const Scenario& sc) {
  if (!sc.elevator_disk) return std::nullopt;
  if (!sc.laws)
    throw InputError(
        sc.file, "elevator_disk", describe(*sc.elevator_disk),
        "flight-control laws (with fcs: none there is no elevator command to perturb)");
  auto reference = sc.elevator_disk->reference_command_rad;
  if (!reference)
    reference = std::make_shared<const std::vector<double>>(nominal_elevator_commands(sc));
  return DiskAboutNominal(*sc.elevator_disk, std::move(reference));
}

// Lowest height above ground of the airframe: the CG clearance and every strip (wing tips).
double lowest_height(const Dynamics& d, const Eigen::VectorXd& x, const DynamicsContext& ctx) {
  const Eigen::Matrix3d c_eb = Dynamics::body_to_earth(x);
  const Eigen::Vector3d down = c_eb.row(2).transpose();
  const double h = -x(StateLayout::kPosition + 2);
  double lowest = h - d.aircraft().ground_clearance_m;
  for (const auto& r : ctx.aero_work.strip_position_b) lowest = std::min(lowest, h - down.dot(r));
  return lowest;
}
// The scenario's wind, trailer and trim increments in a context of `dyn`; the gust's amplitude
// and the turbulence series (drawn for the run) as the run reports them.
DynamicsContext run_context(const Scenario& sc, const Dynamics& dyn, SimulationResult& res) {
  DynamicsContext ctx = dyn.make_context();
  ctx.increments = res.trim.increments;
  ctx.on_trailer = sc.on_trailer;
  ctx.wind.enabled = sc.wind.enabled;
  ctx.wind.gust = sc.wind.gust;
  if (sc.wind.gust) res.gust_amplitude_mps = sc.wind.gust->amplitude_mps;
  if (sc.wind.enabled && sc.wind.series) ctx.wind.series.push_back(*sc.wind.series);
  if (sc.wind.enabled && sc.wind.turbulence)
    ctx.wind.series.push_back(
        models::generate_dryden_series(*sc.wind.turbulence, sc.seed, sc.run_index));
  return ctx;
}

// The pilot's inputs of the scenario's timeline at time t: the throttle ramp from trim to its
// target, the rotation's attitude step, the speed and climb-rate references.
struct PilotTimeline {
  const Scenario& sc;
  ControlInputs trim_inputs;
  double trim_pitch_rad = 0.0;

  [[nodiscard]] fcs::PilotInput at(double t, bool held) const {
    fcs::PilotInput p;
    p.mode = sc.mode;
    p.held = held;
    p.throttle = trim_inputs.throttle;
    if (sc.throttle.enabled && t >= sc.throttle.start_s) {
      const double span = sc.throttle.end_s - sc.throttle.start_s;
      const double f = span > 0.0 ? std::min(1.0, (t - sc.throttle.start_s) / span) : 1.0;
      p.throttle = trim_inputs.throttle + f * (sc.throttle.target - trim_inputs.throttle);
    }
    p.veas_ref_mps = sc.veas_ref_mps;
    p.pitch_attitude_cmd_rad =
        (sc.rotation.enabled && t >= sc.rotation.time_s) ? sc.rotation.pitch_rad : trim_pitch_rad;
    if (sc.climb_rate_ref_mps) {
      p.climb_rate_given = true;
      p.climb_rate_ref_mps = *sc.climb_rate_ref_mps;
    }
    p.elevator_rad = trim_inputs.surface_commands_rad[0];
    return p;
  }
};

ControlInputs to_inputs(const fcs::SurfaceCommands& c) {
  ControlInputs in;
  in.surface_commands_rad = {c.elevator_rad, c.aileron_rad, c.rudder_rad};
  in.throttle = c.throttle;
  return in;
}

// The sensor signals as the FCS receives them: the sensors' own filters, their delays (whole
// samples, started settled at the first sample) and, if the scenario has it, their noise.
class SensorPath {
 public:
  SensorPath(const Scenario& sc, const Dynamics& dyn, const models::SensorSample& initial)
      : dyn_(dyn) {
    const double dt = sc.sample_period_s;
    if (sc.sensor_noise) noise_.emplace(sc.aircraft->sensors, dt, sc.seed, sc.run_index);
    for (std::size_t c = 0; c < models::kSensorChannelCount; ++c) {
      delays_.emplace_back(sc.aircraft->sensors.channels[c].delay_s, dt);
      delays_.back().reset(initial[c]);
    }
  }
  models::SensorSample sample(double t, const Eigen::VectorXd& x, const DynamicsContext& ctx) {
    models::SensorSample s = dyn_.filtered_sensors(t, x, ctx);
    for (std::size_t c = 0; c < s.size(); ++c) s[c] = delays_[c].push(s[c]);
    if (noise_) noise_->corrupt(s);
    return s;
  }

 private:
  const Dynamics& dyn_;
  std::vector<models::SampleDelay> delays_;
  std::optional<models::SensorNoise> noise_;
};

// Why a run ends at t_next after a step, if it does: a non-finite state, the envelope left
// (angle of attack or airspeed), or, after release, ground contact (which is also an event).
// Updates the lowest altitude after release.
struct RunEnd {
  RunStatus status = RunStatus::kOk;
  std::string reason;
};
std::optional<RunEnd> run_end_after_step(const Scenario& sc, const Dynamics& dyn,
                                         const Eigen::VectorXd& x, const DynamicsContext& ctx,
                                         double t_next, SimulationResult& res) {
  if (!x.allFinite())
    return RunEnd{RunStatus::kDiverged, "non-finite state at t = " + std::to_string(t_next) + " s"};
  const double alpha = ctx.record.alpha_rad;
  if (std::abs(alpha) > sc.max_alpha_rad || ctx.record.tas_mps > sc.max_airspeed_mps) {
    std::ostringstream s;
    s << "left the envelope at t = " << t_next << " s: "
      << (std::abs(alpha) > sc.max_alpha_rad ? "alpha_deg = " + std::to_string(alpha * kRadToDeg)
                                             : "tas_mps = " + std::to_string(ctx.record.tas_mps));
    return RunEnd{RunStatus::kDiverged, s.str()};
  }
  if (ctx.on_trailer) return std::nullopt;
  res.min_altitude_after_release_m =
      std::min(res.min_altitude_after_release_m, -x(StateLayout::kPosition + 2));
  const double low = lowest_height(dyn, x, ctx);
  if (low >= 0.0) return std::nullopt;
  std::ostringstream s;
  s << "ground contact at t = " << t_next << " s (airframe " << -low << " m below ground)";
  res.events.push_back({t_next, "ground_contact", s.str()});
  return RunEnd{RunStatus::kGroundContact, s.str()};
}

}  // namespace

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kGroundContact:
      return "ground_contact";
    case RunStatus::kDiverged:
      return "diverged";
    case RunStatus::kSolverError:
      return "solver_error";
    case RunStatus::kTrimFailed:
      return "trim_failed";
  }
  return "unknown";
}

int SimulationResult::channel(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd SimulationResult::column(const std::string& name) const {
  const int c = channel(name);
  if (c < 0) return {};
  return history.col(c);
}

SimulationResult simulate(const Scenario& sc, const SimulationOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  SimulationResult res;
  const Dynamics dyn(sc.aircraft);
  res.trim = trim(dyn, {sc.veas_mps, sc.altitude_m, sc.gamma_rad});
  if (!res.trim.converged) {
    res.status = RunStatus::kTrimFailed;
    res.reason = "trim failed: " + res.trim.reason;
    return res;
  }
  std::optional<DiskAboutNominal> disk = disk_of(sc);
  if (disk) res.events.push_back({0.0, "elevator_disk", describe(*sc.elevator_disk)});
  DynamicsContext ctx = run_context(sc, dyn, res);

  const double dt = sc.sample_period_s;
  const long end_tick = to_tick(sc.end_s, dt);
  const long release_tick = sc.on_trailer ? to_tick(sc.release_s, dt) : -1;
  const long gust_tick =
      (sc.wind.enabled && sc.wind.gust) ? to_tick(sc.wind.gust->start_time_s, dt) : -1;

  Eigen::VectorXd x = res.trim.state;
  ControlInputs u = res.trim.inputs;
  const ControlInputs trim_u = res.trim.inputs;
  const PilotTimeline pilot{sc, trim_u, res.trim.pitch_rad};
  const models::SensorSample initial = dyn.filtered_sensors(0.0, x, ctx);
  SensorPath sensors(sc, dyn, initial);
  std::optional<fcs::FlightControlComputer> fcc;
  if (sc.laws) {
    fcc.emplace(*sc.laws);
    fcs::SurfaceCommands trim_cmd;
    trim_cmd.elevator_rad = trim_u.surface_commands_rad[0];
    trim_cmd.throttle = trim_u.throttle;
    fcc->initialize(to_measurements(initial), pilot.at(0.0, sc.on_trailer), trim_cmd);
  }

  IntegratorOptions solver = sc.solver;
  if (sc.scale_tolerances_by_state)
    solver.absolute_tolerance_scales = dyn.layout().tolerance_scales();
  double tick_start_s = 0.0;  // the elevator disk's command varies inside the sample
  CvodeIntegrator integ(
      dyn.layout().size(),
      [&](double t, const Eigen::Ref<const Eigen::VectorXd>& xs, Eigen::Ref<Eigen::VectorXd> xd) {
        if (disk)
          dyn.derivative(t, xs, disk->applied(u, t - tick_start_s), ctx, xd);
        else
          dyn.derivative(t, xs, u, ctx, xd);
        return xd.allFinite() ? 0 : 1;
      },
      solver);
  Recorder recorder(dyn, fcc.has_value(), disk.has_value());
  res.channels = recorder.names();
  res.min_altitude_after_release_m = -x(StateLayout::kPosition + 2);
  bool restart = true;  // the integrator starts again after a discontinuity
  double t = 0.0;
  for (long k = 0; k <= end_tick; ++k) {
    t = static_cast<double>(k) * dt;
    if (k == release_tick) {
      ctx.on_trailer = false;
      res.events.push_back({t, "release", "the trailer releases the aircraft"});
      restart = true;
    }
    if (k == gust_tick) {
      start_gust(dyn, x, ctx);
      std::ostringstream s;
      s << "1-cos gust H = " << sc.wind.gust->gradient_m
        << " m, U_ds = " << sc.wind.gust->amplitude_mps << " m/s";
      res.events.push_back({t, "gust_start", s.str()});
      restart = true;
    }
    // The sample: sensors, the FCS (or the trim inputs with the pilot's throttle), the record.
    const models::SensorSample measured = sensors.sample(t, x, ctx);
    if (fcc) {
      u = to_inputs(fcc->step(to_measurements(measured), pilot.at(t, ctx.on_trailer)));
    } else {
      u = trim_u;
      u.throttle = pilot.at(t, ctx.on_trailer).throttle;
    }
    tick_start_s = t;
    if (disk) disk->begin_tick(k, u);
    const ControlInputs applied = disk ? disk->applied(u, 0.0) : u;
    const bool recorded = k % sc.output_decimation == 0 || k == end_tick;
    if (options.record_history && recorded)
      recorder.record(t, x, u, applied, ctx, measured, fcc ? &*fcc : nullptr);
    if (options.record_states && recorded) {
      res.state_times_s.push_back(t);
      res.states.push_back(x);
      res.inputs.push_back(applied);
    }
    if (k == end_tick) break;

    // The step to the next sample, and whether the run ends there.
    if (restart || sc.reinitialise_each_sample) integ.reinitialise(t, x);
    restart = false;
    double reached = t;
    const std::string err = integ.advance(static_cast<double>(k + 1) * dt, x, reached);
    if (!err.empty()) {
      res.status = RunStatus::kSolverError;
      res.reason = err + " at t = " + std::to_string(reached) + " s";
      t = reached;
      break;
    }
    if (disk) disk->end_tick(dt);
    const double t_next = static_cast<double>(k + 1) * dt;
    if (const std::optional<RunEnd> end = run_end_after_step(sc, dyn, x, ctx, t_next, res)) {
      res.status = end->status;
      res.reason = end->reason;
      t = t_next;
      break;
    }
  }
  res.end_time_s = t;
  res.history = recorder.matrix();
  res.solver = integ.stats();
  res.wall_time_s = seconds_since(wall_start);
  return res;
}

std::vector<double> nominal_elevator_commands(const Scenario& scenario) {
  Scenario nominal = scenario;
  nominal.wind.enabled = false;
  nominal.elevator_disk.reset();
  nominal.output_decimation = 1;  // every tick
  SimulationOptions options;
  options.record_history = false;
  options.record_states = true;
  const SimulationResult r = simulate(nominal, options);
  std::vector<double> commands_rad;
  commands_rad.reserve(r.inputs.size());
  for (const auto& in : r.inputs) commands_rad.push_back(in.surface_commands_rad[kElevator]);
  return commands_rad;
}

}  // namespace hale::sim
