#include "sim/dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>

#include "common/error.hpp"
#include "models/atmosphere.hpp"

namespace hale::sim {

using models::Control;
using models::SensorChannel;

Dynamics::Dynamics(std::shared_ptr<const models::Aircraft> aircraft)
    : aircraft_(std::move(aircraft)),
      layout_(aircraft_->n_modes, models::unsteady_state_names(*aircraft_)) {
  const auto& s = aircraft_->structure;
  mass_inv_ = s.mass_ff().inverse();
  mass_inv_stiffness_ = mass_inv_ * s.stiffness_ff();
  mass_inv_damping_ = mass_inv_ * s.damping_ff();
  if (aircraft_->aero.unsteady) {
    stiffness_ = s.stiffness_ff();
    damping_ = s.damping_ff();
    const int nm = aircraft_->n_modes;
    Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(6 + nm, 6 + nm);
    mass.topLeftCorner<3, 3>() = aircraft_->mass.properties.mass_kg * Eigen::Matrix3d::Identity();
    mass.block<3, 3>(3, 3) = aircraft_->mass.properties.inertia_cg_kgm2;
    mass.bottomRightCorner(nm, nm) = s.mass_ff();
    const Eigen::MatrixXd apparent = models::apparent_mass_per_density(*aircraft_);
    free_solver_ = ApparentMassSolver::make(mass, apparent);
    held_solver_ = ApparentMassSolver::make(mass.bottomRightCorner(nm, nm),
                                            apparent.bottomRightCorner(nm, nm));
  }
  HALE_DEMAND(
      aircraft_->strip_shapes.rows() == 6 * static_cast<Eigen::Index>(aircraft_->strips.size()) &&
          aircraft_->strip_shapes.cols() == aircraft_->n_modes,
      "Aircraft::strip_shapes does not match the strips: call models::stack_strip_shapes after "
      "editing them");
  for (const auto& st : aircraft_->strips)
    if (st.r_b.x() > forward_most_b_.x()) forward_most_b_ = st.r_b;
}

Dynamics::ApparentMassSolver Dynamics::ApparentMassSolver::make(const Eigen::MatrixXd& mass,
                                                                const Eigen::MatrixXd& apparent) {
  const Eigen::LLT<Eigen::MatrixXd> llt(mass);
  HALE_DEMAND(llt.info() == Eigen::Success, "a positive definite structural mass matrix");
  const Eigen::MatrixXd l_inv =
      llt.matrixL().solve(Eigen::MatrixXd::Identity(mass.rows(), mass.cols()));
  const Eigen::MatrixXd scaled = l_inv * apparent * l_inv.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (scaled + scaled.transpose()));
  HALE_DEMAND(eig.info() == Eigen::Success, "an eigen-decomposition of the apparent mass");
  ApparentMassSolver solver;
  solver.p = l_inv.transpose() * eig.eigenvectors();
  solver.lambda = eig.eigenvalues();
  return solver;
}

void Dynamics::ApparentMassSolver::apply(double density_kgpm3, Eigen::Ref<Eigen::VectorXd> load,
                                         Eigen::Ref<Eigen::VectorXd> work) const {
  work.noalias() = p.transpose() * load;
  work.array() /= 1.0 + density_kgpm3 * lambda.array();
  load.noalias() = p * work;
}

DynamicsContext Dynamics::make_context() const {
  DynamicsContext ctx;
  ctx.aero_work.resize(aircraft_->strips.size(), layout_.aero_lag_count());
  ctx.wind_b.assign(aircraft_->strips.size(), Eigen::Vector3d::Zero());
  if (aircraft_->aero.unsteady) {
    ctx.wind_le_b.assign(aircraft_->strips.size(), Eigen::Vector3d::Zero());
    ctx.generalised_load = Eigen::VectorXd::Zero(6 + layout_.n_modes());
    ctx.generalised_work = Eigen::VectorXd::Zero(6 + layout_.n_modes());
  }
  ctx.modal_force = Eigen::VectorXd::Zero(layout_.n_modes());
  ctx.record.aero.modal_force = Eigen::VectorXd::Zero(layout_.n_modes());
  return ctx;
}

Eigen::Matrix3d Dynamics::body_to_earth(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const double phi = x(StateLayout::kEuler);
  const double theta = x(StateLayout::kEuler + 1);
  const double psi = x(StateLayout::kEuler + 2);
  // C_eb = Rz(psi) Ry(theta) Rx(phi) (aerospace 3-2-1 sequence).
  return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void start_gust(const Dynamics& dynamics, const Eigen::Ref<const Eigen::VectorXd>& x,
                DynamicsContext& ctx) {
  const Eigen::Matrix3d c_eb = Dynamics::body_to_earth(x);
  const Eigen::Vector3d r_e = x.segment<3>(StateLayout::kPosition);
  ctx.wind.gust_front_x_e_m = (r_e + c_eb * dynamics.forward_most_b_).x();
  ctx.wind.gust_started = true;
}

models::AeroState Dynamics::aero_state(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Matrix3d& c_eb, double density_kgpm3,
                                       DynamicsContext& ctx) const {
  const models::Aircraft& ac = *aircraft_;
  const Eigen::Vector3d r_e = x.segment<3>(StateLayout::kPosition);
  const Eigen::Matrix3d c_be = c_eb.transpose();
  const double altitude = -r_e.z();

  // Wind at each strip (the gust is met at each strip's own position).
  const Eigen::Vector3d wind_cg_e = ctx.wind.at(t, r_e);
  const Eigen::Vector3d wind_cg_b = c_be * wind_cg_e;
  const bool spatial = ctx.wind.has_spatial_gust();
  for (std::size_t i = 0; i < ac.strips.size(); ++i)
    ctx.wind_b[i] =
        spatial ? Eigen::Vector3d(c_be * ctx.wind.at(t, r_e + c_eb * ac.strips[i].r_b)) : wind_cg_b;

  models::AeroState as;
  as.v_b = x.segment<3>(StateLayout::kVelocity);
  as.omega_b = x.segment<3>(StateLayout::kRate);
  as.eta = x.data() + layout_.eta();
  as.eta_dot = x.data() + layout_.eta_dot();
  for (int c = 0; c < models::kNumControls; ++c)
    as.controls_rad[static_cast<std::size_t>(c)] = x(layout_.actuator(static_cast<Control>(c)));
  as.density_kgpm3 = density_kgpm3;
  as.cg_height_m = altitude;
  as.c_eb = c_eb;
  as.wind_b = ctx.wind_b.data();
  as.wind_cg_b = wind_cg_b;
  if (ac.aero.unsteady) {
    // Kuessner's function starts when the gust meets the leading edge, a quarter chord ahead.
    for (std::size_t i = 0; i < ac.strips.size(); ++i) {
      const models::Strip& st = ac.strips[i];
      ctx.wind_le_b[i] =
          spatial
              ? Eigen::Vector3d(
                    c_be * ctx.wind.at(t, r_e + c_eb * (st.r_b + 0.25 * st.chord_m * st.chord_b)))
              : ctx.wind_b[i];
    }
    as.wind_le_b = ctx.wind_le_b.data();
    as.lags = x.data() + layout_.aero_lags();
  }
  return as;
}

void Dynamics::settle_aero_lags(double t, Eigen::Ref<Eigen::VectorXd> x,
                                DynamicsContext& ctx) const {
  if (!aircraft_->aero.unsteady) return;
  const double density_kgpm3 = models::isa_atmosphere(-x(StateLayout::kPosition + 2)).density_kgpm3;
  models::AeroState as = aero_state(t, x, body_to_earth(x), density_kgpm3, ctx);
  as.lags_settled = true;
  models::compute_aero_loads(*aircraft_, as, ctx.increments, ctx.aero_work, ctx.record.aero);
  x.segment(layout_.aero_lags(), layout_.aero_lag_count()) = ctx.aero_work.lag_input;
}

void Dynamics::derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                          const ControlInputs& u, DynamicsContext& ctx,
                          Eigen::Ref<Eigen::VectorXd> xdot) const {
  const models::Aircraft& ac = *aircraft_;
  const int nm = layout_.n_modes();
  const Eigen::Vector3d r_e = x.segment<3>(StateLayout::kPosition);
  const Eigen::Vector3d v_b = x.segment<3>(StateLayout::kVelocity);
  const Eigen::Vector3d omega = x.segment<3>(StateLayout::kRate);
  const double* eta = x.data() + layout_.eta();
  const double* eta_dot = x.data() + layout_.eta_dot();
  const Eigen::Matrix3d c_eb = body_to_earth(x);
  const Eigen::Matrix3d c_be = c_eb.transpose();
  const double altitude = -r_e.z();
  const models::Atmosphere atm = models::isa_atmosphere(altitude);
  const bool spatial = ctx.wind.has_spatial_gust();

  const models::AeroState as = aero_state(t, x, c_eb, atm.density_kgpm3, ctx);
  EvaluationRecord& rec = ctx.record;
  models::compute_aero_loads(ac, as, ctx.increments, ctx.aero_work, rec.aero);

  // Propulsion: one motor-speed state drives every propeller.
  const double n_rps = x(layout_.motor());
  Eigen::Vector3d f_prop = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_prop = Eigen::Vector3d::Zero();
  ctx.modal_force = rec.aero.modal_force;
  rec.thrust_n = 0.0;
  rec.shaft_power_w = 0.0;
  const Eigen::Map<const Eigen::VectorXd> eta_dot_v(eta_dot, nm);
  for (const auto& p : ac.propellers) {
    const Eigen::Vector3d v_p =
        v_b + omega.cross(p.r_b) + p.shape_translation * eta_dot_v - as.wind_cg_b;
    const double v_axial = v_p.dot(p.propeller.thrust_axis_b);
    const models::PropellerLoads pl = models::propeller_loads(
        ac.propulsion.table, p.propeller.diameter_m, n_rps, v_axial, atm.density_kgpm3);
    const Eigen::Vector3d f = pl.thrust_n * p.propeller.thrust_axis_b;
    const double spin =
        p.propeller.spin_direction == models::SpinDirection::kClockwise ? 1.0 : -1.0;
    f_prop += f;
    // The air's reaction torque on a clockwise (seen from behind) propeller acts anticlockwise.
    m_prop += p.r_b.cross(f) - spin * pl.torque_nm * p.propeller.thrust_axis_b;
    ctx.modal_force.noalias() += p.shape_translation.transpose() * f;
    rec.thrust_n += pl.thrust_n;
    rec.shaft_power_w += pl.power_w;
    rec.advance_ratio = pl.advance_ratio;
  }
  rec.propulsion_force_b = f_prop;
  rec.propulsion_moment_b = m_prop;

  // Rigid body, Eq. 13 (mean axes: no inertial coupling with the elastic modes, but for the
  // apparent mass of the unsteady model).
  const double phi = x(StateLayout::kEuler);
  const double theta = x(StateLayout::kEuler + 1);
  xdot.segment<3>(StateLayout::kPosition) = c_eb * v_b;
  if (ctx.on_trailer) {
    // The trailer holds attitude and velocity; only the position advances.
    xdot.segment<9>(StateLayout::kEuler).setZero();
  } else {
    const double sp = std::sin(phi), cp = std::cos(phi), tt = std::tan(theta), ct = std::cos(theta);
    xdot(StateLayout::kEuler) = omega.x() + (omega.y() * sp + omega.z() * cp) * tt;
    xdot(StateLayout::kEuler + 1) = omega.y() * cp - omega.z() * sp;
    xdot(StateLayout::kEuler + 2) = (omega.y() * sp + omega.z() * cp) / ct;
    const double m = ac.mass.properties.mass_kg;
    const Eigen::Vector3d g_b = c_be * Eigen::Vector3d(0.0, 0.0, models::kStandardGravityMps2);
    const Eigen::Matrix3d& inertia = ac.mass.properties.inertia_cg_kgm2;
    if (ac.aero.unsteady) {
      ctx.generalised_load.head<3>() = rec.aero.force_b + f_prop + m * (g_b - omega.cross(v_b));
      ctx.generalised_load.segment<3>(3) =
          rec.aero.moment_b + m_prop - omega.cross(inertia * omega);
    } else {
      xdot.segment<3>(StateLayout::kVelocity) =
          (rec.aero.force_b + f_prop) / m + g_b - omega.cross(v_b);
      xdot.segment<3>(StateLayout::kRate) =
          ac.mass.inertia_inverse * (rec.aero.moment_b + m_prop - omega.cross(inertia * omega));
    }
  }

  // Structure, Eq. 14: M u'' + D u' + K u = Phi^T P.
  const Eigen::Map<const Eigen::VectorXd> eta_v(eta, nm);
  xdot.segment(layout_.eta(), nm) = eta_dot_v;
  if (ac.aero.unsteady) {
    // (M + M_a) q'' = loads: the apparent mass couples the rigid body and the modes.
    Eigen::VectorXd& load = ctx.generalised_load;
    load.tail(nm) = ctx.modal_force;
    load.tail(nm).noalias() -= stiffness_ * eta_v;
    load.tail(nm).noalias() -= damping_ * eta_dot_v;
    if (ctx.on_trailer) {
      held_solver_.apply(atm.density_kgpm3, load.tail(nm), ctx.generalised_work.head(nm));
    } else {
      free_solver_.apply(atm.density_kgpm3, load, ctx.generalised_work);
      xdot.segment<3>(StateLayout::kVelocity) = load.head<3>();
      xdot.segment<3>(StateLayout::kRate) = load.segment<3>(3);
    }
    xdot.segment(layout_.eta_dot(), nm) = load.tail(nm);
    xdot.segment(layout_.aero_lags(), layout_.aero_lag_count()) = ctx.aero_work.lag_rate;
  } else {
    xdot.segment(layout_.eta_dot(), nm).noalias() = mass_inv_ * ctx.modal_force;
    xdot.segment(layout_.eta_dot(), nm).noalias() -= mass_inv_stiffness_ * eta_v;
    xdot.segment(layout_.eta_dot(), nm).noalias() -= mass_inv_damping_ * eta_dot_v;
  }

  // Actuators and motor.
  for (int c = 0; c < models::kNumControls; ++c) {
    const auto ctrl = static_cast<Control>(c);
    const int k = layout_.actuator(ctrl);
    const auto d = models::actuator_derivative(ac.actuators[static_cast<std::size_t>(c)],
                                               u.surface_commands_rad[static_cast<std::size_t>(c)],
                                               x(k), x(k + 1), ac.uncertainty.actuator_bandwidth);
    xdot(k) = d.position_dot_radps;
    xdot(k + 1) = d.rate_dot_radps2;
  }
  const auto& motor = ac.propulsion.motor;
  xdot(layout_.motor()) =
      models::motor_speed_derivative(motor, models::motor_speed_command(motor, u.throttle), n_rps);

  // Air data for outputs: the airspeed and angle of attack at the CG as the aerodynamic loads
  // computed them (from the same air-relative velocity).
  const Eigen::Vector3d v_air = v_b - as.wind_cg_b;
  rec.density_kgpm3 = atm.density_kgpm3;
  rec.tas_mps = rec.aero.airspeed_mps;
  rec.veas_mps = models::eas_from_tas(rec.tas_mps, atm.density_kgpm3);
  rec.alpha_rad = rec.aero.alpha_rad;
  rec.beta_rad =
      rec.tas_mps > 1e-9 ? std::asin(std::clamp(v_air.y() / rec.tas_mps, -1.0, 1.0)) : 0.0;

  // Sensor filters driven by what the sensors sense.
  const Eigen::Vector3d wind_probe_b =
      spatial ? Eigen::Vector3d(c_be * ctx.wind.at(t, r_e + c_eb * ac.imu_r_b)) : as.wind_cg_b;
  const models::SensorSample sensed = sensed_from(x, c_eb, atm.density_kgpm3, wind_probe_b);
  for (std::size_t c = 0; c < models::kSensorChannelCount; ++c) {
    const auto ch = static_cast<SensorChannel>(c);
    const int k = layout_.sensor(ch);
    const auto d = models::sensor_filter_derivative(ac.sensors[ch], sensed[c], x(k), x(k + 1));
    xdot(k) = d.output_dot;
    xdot(k + 1) = d.output_rate_dot;
  }
}

models::SensorSample Dynamics::sensed_from(const Eigen::Ref<const Eigen::VectorXd>& x,
                                           const Eigen::Matrix3d& c_eb, double density_kgpm3,
                                           const Eigen::Vector3d& wind_at_probe_b) const {
  const models::Aircraft& ac = *aircraft_;
  const int nm = layout_.n_modes();
  const Eigen::Map<const Eigen::VectorXd> eta(x.data() + layout_.eta(), nm);
  const Eigen::Map<const Eigen::VectorXd> eta_dot(x.data() + layout_.eta_dot(), nm);
  const Eigen::Vector3d omega = x.segment<3>(StateLayout::kRate);
  const Eigen::Vector3d elastic_angle = ac.imu_shape_rotation * eta;
  const Eigen::Vector3d elastic_rate = ac.imu_shape_rotation * eta_dot;
  const Eigen::Vector3d v_b = x.segment<3>(StateLayout::kVelocity);
  // Air-data probe at the sensor position: rigid and elastic motion relative to the local air.
  const Eigen::Vector3d v_probe =
      v_b + omega.cross(ac.imu_r_b) + ac.imu_shape_translation * eta_dot - wind_at_probe_b;
  const double climb_rate = -(c_eb.row(2).dot(v_b));
  models::SensorSample s{};
  s[static_cast<std::size_t>(SensorChannel::kPitchRate)] = omega.y() + elastic_rate.y();
  s[static_cast<std::size_t>(SensorChannel::kPitch)] =
      x(StateLayout::kEuler + 1) + elastic_angle.y();
  s[static_cast<std::size_t>(SensorChannel::kRoll)] = x(StateLayout::kEuler) + elastic_angle.x();
  s[static_cast<std::size_t>(SensorChannel::kRollRate)] = omega.x() + elastic_rate.x();
  s[static_cast<std::size_t>(SensorChannel::kYawRate)] = omega.z() + elastic_rate.z();
  s[static_cast<std::size_t>(SensorChannel::kVeas)] =
      models::eas_from_tas(v_probe.norm(), density_kgpm3);
  s[static_cast<std::size_t>(SensorChannel::kAltitude)] = -x(StateLayout::kPosition + 2);
  s[static_cast<std::size_t>(SensorChannel::kClimbRate)] = climb_rate;
  return s;
}

models::SensorSample Dynamics::sensed_signals(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                              const DynamicsContext& ctx) const {
  const Eigen::Vector3d r_e = x.segment<3>(StateLayout::kPosition);
  const Eigen::Matrix3d c_eb = body_to_earth(x);
  const Eigen::Vector3d wind_b = c_eb.transpose() * ctx.wind.at(t, r_e + c_eb * aircraft_->imu_r_b);
  return sensed_from(x, c_eb, models::isa_atmosphere(-r_e.z()).density_kgpm3, wind_b);
}

models::SensorSample Dynamics::filtered_sensors(double t,
                                                const Eigen::Ref<const Eigen::VectorXd>& x,
                                                const DynamicsContext& ctx) const {
  const models::SensorSample sensed = sensed_signals(t, x, ctx);
  models::SensorSample out{};
  for (std::size_t c = 0; c < models::kSensorChannelCount; ++c) {
    const auto ch = static_cast<SensorChannel>(c);
    out[c] = models::sensor_filter_output(aircraft_->sensors[ch], sensed[c], x(layout_.sensor(ch)));
  }
  return out;
}

}  // namespace hale::sim
