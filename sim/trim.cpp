#include "sim/trim.hpp"

#include <Eigen/LU>

#include <cmath>
#include <numbers>
#include <sstream>

#include "models/atmosphere.hpp"

namespace hale::sim {
namespace {
using models::Control;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Unknowns {
  // z = [alpha, elevator, motor speed, eta...]
  static constexpr int kAlpha = 0;
  static constexpr int kElevator = 1;
  static constexpr int kMotor = 2;
  static constexpr int kModes = 3;
};

class TrimProblem {
 public:
  TrimProblem(const Dynamics& d, const TrimTarget& target)
      : d_(d),
        layout_(d.layout()),
        target_(target),
        ctx_(d.make_context()),
        xdot_(Eigen::VectorXd::Zero(layout_.size())) {
    const double rho = models::isa_atmosphere(target.altitude_m).density_kgpm3;
    tas_ = models::tas_from_eas(target.veas_mps, rho);
  }

  // The state of the unknowns, with the aerodynamic lags settled (steady flow).
  [[nodiscard]] Eigen::VectorXd state(const Eigen::VectorXd& z) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(layout_.size());
    const double alpha = z(Unknowns::kAlpha);
    x(StateLayout::kPosition + 2) = -target_.altitude_m;
    x(StateLayout::kEuler + 1) = alpha + target_.gamma_rad;
    x(StateLayout::kVelocity) = tas_ * std::cos(alpha);
    x(StateLayout::kVelocity + 2) = tas_ * std::sin(alpha);
    x.segment(layout_.eta(), layout_.n_modes()) = z.tail(layout_.n_modes());
    x(layout_.actuator(Control::kElevator)) = z(Unknowns::kElevator);
    x(layout_.motor()) = z(Unknowns::kMotor);
    d_.settle_aero_lags(0.0, x, ctx_);
    return x;
  }

  [[nodiscard]] ControlInputs inputs(const Eigen::VectorXd& z) const {
    ControlInputs u;
    u.surface_commands_rad[static_cast<std::size_t>(Control::kElevator)] = z(Unknowns::kElevator);
    const auto& m = d_.aircraft().propulsion.motor;
    u.throttle = (z(Unknowns::kMotor) - m.speed_min_rps) / (m.speed_max_rps - m.speed_min_rps);
    return u;
  }

  // Scaled equilibrium residual: body accelerations in g, pitch acceleration, modal accelerations.
  Eigen::VectorXd residual(const Eigen::VectorXd& z) {
    const Eigen::VectorXd x = state(z);
    ControlInputs u = inputs(z);
    u.throttle = std::clamp(u.throttle, 0.0, 1.0);  // the motor state itself is the unknown
    d_.derivative(0.0, x, u, ctx_, xdot_);
    Eigen::VectorXd r(Unknowns::kModes + layout_.n_modes());
    const double g = models::kStandardGravityMps2;
    r(0) = xdot_(StateLayout::kVelocity) / g;
    r(1) = xdot_(StateLayout::kVelocity + 2) / g;
    r(2) = xdot_(StateLayout::kRate + 1);
    r.tail(layout_.n_modes()) = xdot_.segment(layout_.eta_dot(), layout_.n_modes());
    return r;
  }

  [[nodiscard]] double tas() const { return tas_; }
  DynamicsContext& context() { return ctx_; }

 private:
  const Dynamics& d_;
  const StateLayout& layout_;
  TrimTarget target_;
  DynamicsContext ctx_;
  Eigen::VectorXd xdot_;
  double tas_ = 0.0;
};

std::string deg_text(double rad) {
  std::ostringstream s;
  s.precision(3);
  s << rad / kDeg << " deg";
  return s.str();
}

// Sets the sensor filter states to their steady values for the state x.
void settle_sensors(const Dynamics& d, DynamicsContext& ctx, Eigen::VectorXd& x) {
  const auto sensed = d.sensed_signals(0.0, x, ctx);
  for (std::size_t c = 0; c < models::kSensorChannelCount; ++c) {
    const auto ch = static_cast<models::SensorChannel>(c);
    x(d.layout().sensor(ch)) = sensed[c];
    x(d.layout().sensor(ch) + 1) = 0.0;
  }
}
}  // namespace

double tip_deflection_m(const models::Aircraft& aircraft,
                        const Eigen::Ref<const Eigen::VectorXd>& eta) {
  const auto& s = aircraft.structure;
  int tip = 0;
  for (int i = 0; i < s.node_count(); ++i)
    if (s.node_positions_b_m()(1, i) > s.node_positions_b_m()(1, tip)) tip = i;
  const Eigen::Vector3d u_tip = s.node_shape(tip).translation * eta;
  const Eigen::Vector3d u_root = s.node_shape(s.centre_node()).translation * eta;
  return -(u_tip.z() - u_root.z());
}

AircraftCoefficients aircraft_coefficients(const Dynamics& d, const Eigen::VectorXd& state,
                                           const models::DerivativeIncrements& increments) {
  DynamicsContext ctx = d.make_context();
  ctx.increments = increments;
  Eigen::VectorXd x = state;
  d.settle_aero_lags(0.0, x, ctx);
  Eigen::VectorXd xdot = Eigen::VectorXd::Zero(d.layout().size());
  d.derivative(0.0, x, ControlInputs{}, ctx, xdot);
  const auto& a = ctx.record.aero;
  const auto& ref = d.aircraft().reference;
  const double qs = a.dynamic_pressure_pa * ref.area_m2;
  // Lift is the aerodynamic force perpendicular to the velocity in the symmetry plane.
  const Eigen::Vector3d lift_dir(std::sin(a.alpha_rad), 0.0, -std::cos(a.alpha_rad));
  return {a.force_b.dot(lift_dir) / qs, a.moment_b.y() / (qs * ref.chord_m)};
}

TrimResult trim(const Dynamics& d, const TrimTarget& target, const TrimOptions& options) {
  const auto& ac = d.aircraft();
  const auto& layout = d.layout();
  TrimProblem problem(d, target);
  const int nz = Unknowns::kModes + layout.n_modes();
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nz);
  const auto& motor = ac.propulsion.motor;
  z(Unknowns::kAlpha) = 3.0 * kDeg;
  z(Unknowns::kMotor) = 0.5 * (motor.speed_min_rps + motor.speed_max_rps);

  TrimResult out;
  Eigen::VectorXd r = problem.residual(z);
  double norm = r.norm();
  const Eigen::VectorXd step_sizes = [&] {
    Eigen::VectorXd h = Eigen::VectorXd::Constant(nz, 1e-6);
    h(Unknowns::kMotor) = 1e-4;
    return h;
  }();
  for (out.iterations = 0;
       out.iterations < options.max_iterations && norm > options.residual_tolerance;
       ++out.iterations) {
    Eigen::MatrixXd jac(nz, nz);
    for (int j = 0; j < nz; ++j) {
      Eigen::VectorXd zp = z, zm = z;
      zp(j) += step_sizes(j);
      zm(j) -= step_sizes(j);
      jac.col(j) = (problem.residual(zp) - problem.residual(zm)) / (2.0 * step_sizes(j));
    }
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(jac);
    Eigen::VectorXd dz = -lu.solve(r);
    if (!dz.allFinite()) break;
    // Keep the angle-of-attack step moderate: the polar is nonlinear past stall.
    const double max_alpha_step = 3.0 * kDeg;
    if (std::abs(dz(Unknowns::kAlpha)) > max_alpha_step)
      dz *= max_alpha_step / std::abs(dz(Unknowns::kAlpha));
    double lambda = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 20; ++ls, lambda *= 0.5) {
      const Eigen::VectorXd zt = z + lambda * dz;
      const Eigen::VectorXd rt = problem.residual(zt);
      if (rt.allFinite() && rt.norm() < (1.0 - 1e-4 * lambda) * norm) {
        z = zt;
        r = rt;
        norm = rt.norm();
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
  }
  out.residual_norm = norm;
  out.alpha_rad = z(Unknowns::kAlpha);
  out.pitch_rad = out.alpha_rad + target.gamma_rad;
  out.elevator_rad = z(Unknowns::kElevator);
  out.motor_speed_rps = z(Unknowns::kMotor);
  out.inputs = problem.inputs(z);
  out.throttle = out.inputs.throttle;
  out.tas_mps = problem.tas();
  out.state = problem.state(z);
  out.tip_deflection_m = tip_deflection_m(ac, z.tail(layout.n_modes()));
  out.thrust_n = problem.context().record.thrust_n;
  const auto& wing_polar = ac.polars[static_cast<std::size_t>(ac.surfaces.front().polar)];
  out.stall_alpha_rad = wing_polar.stall_alpha_rad();

  if (!(norm <= options.residual_tolerance)) {
    std::ostringstream s;
    s << "no convergence: residual " << norm << " after " << out.iterations << " iterations";
    out.reason = s.str();
    return out;
  }
  const auto& elev = ac.actuators[static_cast<std::size_t>(Control::kElevator)];
  if (out.elevator_rad < elev.min_rad || out.elevator_rad > elev.max_rad) {
    out.reason = "needs elevator " + deg_text(out.elevator_rad) + ", limit " +
                 deg_text(out.elevator_rad < 0 ? elev.min_rad : elev.max_rad);
    return out;
  }
  if (out.throttle < 0.0 || out.throttle > 1.0) {
    std::ostringstream s;
    s << "needs throttle " << out.throttle << " (motor speed " << out.motor_speed_rps
      << " rev/s), available 0..1";
    out.reason = s.str();
    return out;
  }
  if (out.alpha_rad > out.stall_alpha_rad - options.alpha_stall_margin_rad) {
    out.reason = "needs alpha " + deg_text(out.alpha_rad) + ", wing section stalls at " +
                 deg_text(out.stall_alpha_rad);
    return out;
  }
  out.converged = true;
  settle_sensors(d, problem.context(), out.state);

  // Derivatives at the trim with the modes frozen, by central differences in w and q.
  const double qsc_h = 1e-4;
  const auto coeff_at = [&](double dalpha, double dq) {
    Eigen::VectorXd x = out.state;
    const double a = out.alpha_rad + dalpha;
    x(StateLayout::kVelocity) = out.tas_mps * std::cos(a);
    x(StateLayout::kVelocity + 2) = out.tas_mps * std::sin(a);
    x(StateLayout::kRate + 1) = dq;
    return aircraft_coefficients(d, x, {});
  };
  const auto cp = coeff_at(qsc_h, 0.0), cm = coeff_at(-qsc_h, 0.0);
  out.cm_alpha_per_rad = (cp.cm - cm.cm) / (2.0 * qsc_h);
  out.cl_alpha_per_rad = (cp.cl - cm.cl) / (2.0 * qsc_h);
  const double q_step = qsc_h * 2.0 * out.tas_mps / ac.reference.chord_m;  // q_hat step = qsc_h
  const auto qp = coeff_at(0.0, q_step), qm = coeff_at(0.0, -q_step);
  out.cm_q_per_rad = (qp.cm - qm.cm) / (2.0 * qsc_h);
  out.increments = derivative_increments(out, ac.uncertainty);
  return out;
}

models::DerivativeIncrements derivative_increments(const TrimResult& trim,
                                                   const models::UncertaintyFactors& factors) {
  models::DerivativeIncrements inc;
  inc.alpha_ref_rad = trim.alpha_rad;
  inc.delta_cm_alpha = (factors.cm_alpha - 1.0) * trim.cm_alpha_per_rad;
  inc.delta_cm_q = (factors.cm_q - 1.0) * trim.cm_q_per_rad;
  inc.delta_cl_alpha = (factors.cl_alpha - 1.0) * trim.cl_alpha_per_rad;
  return inc;
}

}  // namespace hale::sim
