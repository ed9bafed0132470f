#include "models/aero_loads.hpp"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <span>

#include "models/unsteady_aero.hpp"

namespace hale::models {

void AeroWorkspace::resize(std::size_t n_strips, Eigen::Index n_lags) {
  strip_force_b.assign(n_strips, Eigen::Vector3d::Zero());
  strip_moment_b.assign(n_strips, Eigen::Vector3d::Zero());
  strip_position_b.assign(n_strips, Eigen::Vector3d::Zero());
  strip_alpha_rad.assign(n_strips, 0.0);
  strip_flow.assign(n_strips, StripFlow{});
  const auto n6 = 6 * static_cast<Eigen::Index>(n_strips);
  strip_motion.setZero(n6);
  strip_rate.setZero(n6);
  strip_load.setZero(n6);
  lag_input.setZero(n_lags);
  lag_rate.setZero(n_lags);
}

Eigen::Index unsteady_state_count(const Aircraft& aircraft) {
  if (!aircraft.aero.unsteady) return 0;
  Eigen::Index n = kUnsteadyStripStates * static_cast<Eigen::Index>(aircraft.strips.size());
  for (const SurfaceInfo& surf : aircraft.surfaces)
    if (surf.downwash_source >= 0) ++n;
  return n;
}

std::vector<std::string> unsteady_state_names(const Aircraft& aircraft) {
  std::vector<std::string> names;
  if (!aircraft.aero.unsteady) return names;
  for (const SurfaceInfo& surf : aircraft.surfaces)
    for (int j = 0; j < surf.strip_count; ++j) {
      char number[16];
      std::snprintf(number, sizeof number, "%02d", j + 1);
      for (const std::string_view lag : kUnsteadyStripStateNames)
        names.push_back(surf.name + "_strip" + number + "_" + std::string(lag));
    }
  for (const SurfaceInfo& surf : aircraft.surfaces)
    if (surf.downwash_source >= 0) names.push_back(surf.name + "_downwash_lag_rad");
  return names;
}

namespace {
// The strip's section for the unsteady model: loads referred to the quarter chord (a = -1/2),
// where the strip's position, its mode shapes and the polar's moment are.
UnsteadyStripSection unsteady_section(const Strip& strip) noexcept {
  UnsteadyStripSection section;
  section.semi_chord_m = 0.5 * strip.chord_m;
  section.elastic_axis_a = -0.5;
  return section;
}
}  // namespace

Eigen::MatrixXd apparent_mass_per_density(const Aircraft& aircraft) {
  const int nm = aircraft.n_modes;
  const Eigen::Index n = 6 + nm;
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n, n);
  if (!aircraft.aero.unsteady) return mass;
  constexpr int kPlungeAccel = 2, kPitchAccel = 4;  // inputs of UnsteadyStripStateSpace
  for (std::size_t i = 0; i < aircraft.strips.size(); ++i) {
    const Strip& st = aircraft.strips[i];
    // Lift (up, along -normal) and nose-up moment per unit span and density, from the plunge
    // (down) and pitch accelerations: the strip model's own feed-through.
    const UnsteadyStripStateSpace ss = unsteady_strip_state_space(unsteady_section(st), 1.0, 1.0);
    Eigen::Matrix2d coupling;
    coupling << ss.d(0, kPlungeAccel), ss.d(0, kPitchAccel), -ss.d(1, kPlungeAccel),
        -ss.d(1, kPitchAccel);
    const double width_m = st.area_m2 / st.chord_m;
    // Plunge and pitch accelerations of the strip from the generalised accelerations:
    // h_ddot = normal . (v_dot + omega_dot x r + Phi_t eta_ddot), alpha_ddot = span . (omega_dot +
    // Phi_r eta_ddot).
    Eigen::Matrix<double, 2, Eigen::Dynamic> motion(2, n);
    motion.setZero();
    motion.block<1, 3>(0, 0) = st.normal_b.transpose();
    motion.block<1, 3>(0, 3) = st.r_b.cross(st.normal_b).transpose();
    motion.block(0, 6, 1, nm) = st.normal_b.transpose() * st.shape_translation;
    motion.block<1, 3>(1, 3) = st.span_b.transpose();
    motion.block(1, 6, 1, nm) = st.span_b.transpose() * st.shape_rotation;
    // The generalised load of -lift along the normal and the moment along the span is
    // -motion^T [L; -M]: the mass is motion^T diag(1, -1) D motion, symmetric by reciprocity.
    mass.noalias() += width_m * motion.transpose() * (coupling * motion);
  }
  return 0.5 * (mass + mass.transpose());
}

double ground_effect_factor(double height_m, double span_m) {
  const double x = 16.0 * std::max(height_m, 1e-3) / span_m;
  return x * x / (1.0 + x * x);
}

namespace {
constexpr int kUnsteadyLagsWagner = static_cast<int>(kWagnerLags);
constexpr int kUnsteadyLagsKuessner = static_cast<int>(kKuessnerLags);

// What the strips of one surface share.
struct SurfacePass {
  const Aircraft& aircraft;
  const AeroState& state;
  const SurfaceInfo& surface;
  const AirfoilPolar& polar;
  Eigen::Vector3d down_e;  // earth-down in body axes
  double downwash_rad;
  bool unsteady;
  bool lagging;  // unsteady and the lags not settled
};

// Strip i's deformed geometry, its air velocity and the angle it meets (the geometric one less
// the downwash; with the unsteady model shifted by the lags' deficit, whose inputs and rates it
// writes into `work` with the strip's position). Written into f in place, the workspace's own
// row of flows (a returned StripFlow was copied there).
void fill_strip_flow(const SurfacePass& pass, std::size_t i, AeroWorkspace& work, StripFlow& f) {
  const AeroState& s = pass.state;
  const Strip& st = pass.aircraft.strips[i];
  const auto row = 6 * static_cast<Eigen::Index>(i);
  const auto lag_row = kUnsteadyStripStates * static_cast<Eigen::Index>(i);
  f = StripFlow{};
  f.r = st.r_b + work.strip_motion.segment<3>(row);
  const Eigen::Vector3d theta = work.strip_motion.segment<3>(row + 3);
  Eigen::Vector3d v = s.v_b + s.omega_b.cross(f.r) + work.strip_rate.segment<3>(row);
  if (s.wind_b != nullptr) v -= s.wind_b[i];
  f.xc = st.chord_b + theta.cross(st.chord_b);
  f.yc = st.span_b + theta.cross(st.span_b);
  f.zc = st.normal_b + theta.cross(st.normal_b);
  f.u = v.dot(f.xc);
  f.w = v.dot(f.zc);
  f.v2 = f.u * f.u + f.w * f.w;
  work.strip_position_b[i] = f.r;
  f.moving = !(f.v2 < 1e-8);
  if (!f.moving) {
    work.strip_force_b[i].setZero();
    work.strip_moment_b[i].setZero();
    work.strip_load.segment<6>(row).setZero();
    if (pass.unsteady) {
      work.lag_input.segment<kUnsteadyStripStates>(lag_row).setZero();
      work.lag_rate.segment<kUnsteadyStripStates>(lag_row).setZero();
    }
    return;
  }
  f.speed = std::sqrt(f.v2);
  f.phi = std::atan2(f.w, f.u) - pass.downwash_rad;
  f.kappa = pass.surface.induced_factor;
  if (pass.aircraft.aero.ground_effect) {
    const double height = s.cg_height_m - pass.down_e.dot(f.r);
    f.kappa *= ground_effect_factor(height, pass.surface.span_m);
  }
  f.delta = st.control == Control::kNone
                ? 0.0
                : st.control_sign * s.controls_rad[static_cast<std::size_t>(st.control)];
  f.dcl = st.dcl_dcontrol * f.delta;
  if (!pass.unsteady) return;
  // Circulation from the wash at the three-quarter chord (motion, elastic motion, the control's
  // lift as its equivalent angle) through Wagner's function, and from the gust met at the leading
  // edge through Kuessner's. The lags shift the angle the polar sees by their deficit, so settled
  // lags give the quasi-steady angle exactly.
  const double pitch_rate_radps = (s.omega_b + work.strip_rate.segment<3>(row + 3)).dot(f.yc);
  const double gust_c4_mps = s.wind_b != nullptr ? -s.wind_b[i].dot(f.zc) : 0.0;
  const double gust_le_mps = s.wind_le_b != nullptr ? -s.wind_le_b[i].dot(f.zc) : gust_c4_mps;
  // The quarter-chord wash of the quasi-steady model without the gust, and the wash at the
  // three-quarter chord (plus the strip's pitch rate times the half chord).
  const double wash_c4_mps =
      f.speed * (f.phi + f.dcl / pass.polar.lift_slope_per_rad()) - gust_c4_mps;
  const UnsteadyStripSection section = unsteady_section(st);
  UnsteadyStripInput in;
  in.airspeed_mps = f.speed;
  in.density_kgpm3 = s.density_kgpm3;
  in.wash_34_mps =
      three_quarter_chord_wash_mps(section, f.speed, 0.0, wash_c4_mps, pitch_rate_radps);
  in.gust_mps = gust_le_mps;
  in.pitch_rate_radps = pitch_rate_radps;
  const UnsteadyStripRates rates =
      unsteady_strip_rates(section, Eigen::Map<const UnsteadyStripState>(s.lags + lag_row), in);
  work.lag_input.segment<kUnsteadyLagsWagner>(lag_row).setConstant(in.wash_34_mps);
  work.lag_input.segment<kUnsteadyLagsKuessner>(lag_row + kUnsteadyLagsWagner)
      .setConstant(gust_le_mps);
  const double circulatory_mps = pass.lagging ? rates.circulatory_wash_mps : in.wash_34_mps;
  const double gust_mps = pass.lagging ? rates.gust_wash_mps : gust_le_mps;
  if (pass.lagging)
    work.lag_rate.segment<kUnsteadyStripStates>(lag_row) = rates.state_dot_mps2;
  else
    work.lag_rate.segment<kUnsteadyStripStates>(lag_row).setZero();
  f.phi += ((circulatory_mps - wash_c4_mps) + (gust_mps - gust_c4_mps)) / f.speed;
  // Apparent mass: the pitch-rate terms here; the accelerations' in the mass matrix.
  const double width_m = st.area_m2 / st.chord_m;
  f.apparent_force = -(rates.loads.apparent_mass_lift_npm * width_m) * f.zc;
  f.apparent_moment = (rates.loads.pitch_moment_ea_nmpm * width_m) * f.yc;
}

// One Newton step on a = phi - kappa * (c_l(a) + dcl); returns the step.
double newton_step(const AirfoilPolar& polar, StripFlow& f) {
  double slope = 0.0;
  const double cl = polar.lift(f.alpha_rad, slope);
  const double residual = f.alpha_rad - f.phi + f.kappa * (cl + f.dcl);
  const double df = 1.0 + f.kappa * slope;
  // Past stall the slope can make df small or negative: fall back to a damped fixed point.
  const double step = df > 0.2 ? residual / df : 0.5 * residual;
  f.alpha_rad -= step;
  return step;
}

// Solves a = phi - kappa * (c_l(a) + dcl) for every moving strip by Newton's method on the
// polar. The start is the solution for the linear lift curve (exact below stall but for the
// table's curvature), so attached flow converges in two or three iterations. The strips take
// their steps in turn, one of each per round: the steps of different strips are independent, so
// the processor overlaps their table lookups and divisions (strip after strip, it waited on
// each). Every strip takes the very steps it would alone.
void solve_effective_alphas(const AirfoilPolar& polar, std::span<StripFlow> flows) {
  constexpr int kMaxIterations = 8;
  const double slope0 = polar.lift_slope_per_rad();
  for (StripFlow& f : flows) {
    f.alpha_rad = (f.phi + f.kappa * (slope0 * polar.zero_lift_alpha_rad() - f.dcl)) /
                  (1.0 + f.kappa * slope0);
    f.converged = !f.moving;
  }
  for (int it = 0; it < kMaxIterations; ++it) {
    bool all_converged = true;
    for (StripFlow& f : flows) {
      if (f.converged) continue;
      f.converged = std::abs(newton_step(polar, f)) < 1e-11;
      all_converged = all_converged && f.converged;
    }
    if (all_converged) break;
  }
}

// Strip i's loads at its effective angle, into `work` and summed into `out`, with its c_l q S
// and q S for the surface's mean c_l.
void add_strip_loads(const SurfacePass& pass, std::size_t i, const StripFlow& f,
                     AeroWorkspace& work, AeroLoads& out, double& cl_q_area, double& q_area) {
  const AeroState& s = pass.state;
  const Strip& st = pass.aircraft.strips[i];
  const auto row = 6 * static_cast<Eigen::Index>(i);
  const double a = f.alpha_rad;
  const PolarPoint p = pass.polar.at(a);
  const double cl = p.cl + f.dcl;
  const double cd = p.cd * pass.aircraft.uncertainty.cd0;
  const double cm = p.cm + st.dcm_dcontrol * f.delta;
  const double q = 0.5 * s.density_kgpm3 * f.v2;
  // Effective motion direction: the geometric one (u, w)/V turned by the induced angle.
  const double induced = f.phi + pass.downwash_rad - a;
  const double ci = std::cos(induced);
  const double si = std::sin(induced);
  const double cphi = f.u / f.speed;
  const double sphi = f.w / f.speed;
  const Eigen::Vector3d flow = (cphi * ci + sphi * si) * f.xc + (sphi * ci - cphi * si) * f.zc;
  const Eigen::Vector3d lift_dir = f.yc.cross(flow);
  Eigen::Vector3d force = q * st.area_m2 * (cl * lift_dir - cd * flow);
  Eigen::Vector3d moment = (q * st.area_m2 * st.chord_m * cm) * f.yc;
  if (pass.unsteady) {
    force += f.apparent_force;
    moment += f.apparent_moment;
  }
  work.strip_force_b[i] = force;
  work.strip_moment_b[i] = moment;
  work.strip_alpha_rad[i] = a;
  out.force_b += force;
  out.moment_b += f.r.cross(force) + moment;
  work.strip_load.segment<3>(row) = force;
  work.strip_load.segment<3>(row + 3) = moment;
  cl_q_area += cl * q * st.area_m2;
  q_area += q * st.area_m2;
}
}  // namespace

void compute_aero_loads(const Aircraft& aircraft, const AeroState& s,
                        const DerivativeIncrements& inc, AeroWorkspace& work, AeroLoads& out) {
  const int nm = aircraft.n_modes;
  const Eigen::Map<const Eigen::VectorXd> eta(s.eta, nm);
  const Eigen::Map<const Eigen::VectorXd> eta_dot(s.eta_dot, nm);
  out.force_b.setZero();
  out.moment_b.setZero();
  out.modal_force.setZero();
  // Earth-down component of a body vector: the third row of the body-to-earth rotation.
  const Eigen::Vector3d down_e = s.c_eb.row(2).transpose();
  std::array<double, kMaxSurfaces> surface_cl{};
  work.strip_motion.noalias() = aircraft.strip_shapes * eta;
  work.strip_rate.noalias() = aircraft.strip_shapes * eta_dot;
  const bool unsteady = aircraft.aero.unsteady;
  const bool lagging = unsteady && !s.lags_settled;
  assert(!unsteady ||
         (s.lags != nullptr && work.lag_rate.size() == unsteady_state_count(aircraft)));
  Eigen::Index downwash_lag =
      kUnsteadyStripStates * static_cast<Eigen::Index>(aircraft.strips.size());
  const double cg_airspeed_mps = (s.v_b - s.wind_cg_b).norm();
  for (std::size_t k = 0; k < aircraft.surfaces.size(); ++k) {
    const SurfaceInfo& surf = aircraft.surfaces[k];
    const AirfoilPolar& polar = aircraft.polars[static_cast<std::size_t>(surf.polar)];
    double downwash = 0.0;
    if (surf.downwash_source >= 0) {
      // Far-field lifting-line downwash 2 C_L / (pi e AR) of the source, reduced near the ground.
      const auto src = static_cast<std::size_t>(surf.downwash_source);
      const auto& source = aircraft.surfaces[src];
      const double ge =
          aircraft.aero.ground_effect ? ground_effect_factor(s.cg_height_m, source.span_m) : 1.0;
      downwash = surf.downwash_factor * 2.0 * source.induced_factor * surface_cl[src] * ge;
      if (unsteady) {
        // The wake reaches this surface l / V later: a first-order lag of that time constant.
        const Eigen::Index i = downwash_lag++;
        work.lag_input(i) = downwash;
        work.lag_rate(i) =
            lagging ? cg_airspeed_mps / surf.downwash_lag_distance_m * (downwash - s.lags[i]) : 0.0;
        if (lagging) downwash = s.lags[i];
      }
      out.tail_downwash_rad = downwash;
    }
    const SurfacePass pass{aircraft, s, surf, polar, down_e, downwash, unsteady, lagging};
    const auto first = static_cast<std::size_t>(surf.first_strip);
    const auto count = static_cast<std::size_t>(surf.strip_count);
    const std::span<StripFlow> flows(work.strip_flow.data() + first, count);
    for (std::size_t j = 0; j < count; ++j) fill_strip_flow(pass, first + j, work, flows[j]);
    solve_effective_alphas(polar, flows);
    double cl_q_area = 0.0;
    double q_area = 0.0;
    for (std::size_t j = 0; j < count; ++j)
      if (flows[j].moving) add_strip_loads(pass, first + j, flows[j], work, out, cl_q_area, q_area);
    surface_cl[k] = q_area > 0.0 ? cl_q_area / q_area : 0.0;
  }
  out.modal_force.noalias() += aircraft.strip_shapes.transpose() * work.strip_load;

  out.wing_cl = surface_cl[0];
  // Aircraft-level air data at the CG: used by the uncertainty increments and the fuselage drag.
  const Eigen::Vector3d v = s.v_b - s.wind_cg_b;
  const double airspeed = v.norm();
  out.airspeed_mps = airspeed;
  out.alpha_rad = std::atan2(v.z(), v.x());
  out.dynamic_pressure_pa = 0.5 * s.density_kgpm3 * airspeed * airspeed;
  if (airspeed > 1e-6) {
    const IncrementArguments a =
        increment_arguments(aircraft.reference, out, s.omega_b.y(), inc.alpha_ref_rad);
    out.moment_b.y() += inc.delta_cm_alpha * a.cm_alpha_nm + inc.delta_cm_q * a.cm_q_nm;
    out.force_b += inc.delta_cl_alpha * a.cl_alpha_n;
    const double cda = aircraft.aero.fuselage_drag_area_m2;
    if (cda > 0.0) {
      const Eigen::Vector3d drag = -0.5 * s.density_kgpm3 * airspeed * cda * v;
      out.force_b += drag;
      out.moment_b += aircraft.aero.fuselage_drag_point_b.cross(drag);
    }
  }
  out.force_b += inc.force_b;
  out.moment_b += inc.moment_b;
}

IncrementArguments increment_arguments(const ReferenceGeometry& ref, const AeroLoads& loads,
                                       double pitch_rate_radps, double alpha_ref_rad) {
  IncrementArguments a;
  if (!(loads.airspeed_mps > 1e-6)) return a;
  const double qbar_s = loads.dynamic_pressure_pa * ref.area_m2;
  const double dalpha = loads.alpha_rad - alpha_ref_rad;
  a.cm_alpha_nm = qbar_s * ref.chord_m * dalpha;
  a.cm_q_nm = qbar_s * ref.chord_m * pitch_rate_radps * ref.chord_m / (2.0 * loads.airspeed_mps);
  // Perpendicular to the velocity in the symmetry plane (lift is "up").
  a.cl_alpha_n =
      qbar_s * dalpha * Eigen::Vector3d(std::sin(loads.alpha_rad), 0.0, -std::cos(loads.alpha_rad));
  return a;
}

}  // namespace hale::models
