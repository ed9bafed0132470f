#include "sim/load_recovery.hpp"

#include <Eigen/Geometry>

#include "models/atmosphere.hpp"

namespace hale::sim {

std::vector<CutLoads> recover_wing_loads(const Dynamics& d,
                                         const Eigen::Ref<const Eigen::VectorXd>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& xdot,
                                         const DynamicsContext& ctx) {
  const auto& ac = d.aircraft();
  const auto& layout = d.layout();
  const int nm = layout.n_modes();
  const Eigen::Vector3d v = x.segment<3>(StateLayout::kVelocity);
  const Eigen::Vector3d omega = x.segment<3>(StateLayout::kRate);
  const Eigen::Vector3d vdot = xdot.segment<3>(StateLayout::kVelocity);
  const Eigen::Vector3d omega_dot = xdot.segment<3>(StateLayout::kRate);
  const Eigen::Map<const Eigen::VectorXd> eta(x.data() + layout.eta(), nm);
  const Eigen::Map<const Eigen::VectorXd> eta_ddot(xdot.data() + layout.eta_dot(), nm);
  const Eigen::Matrix3d c_be = Dynamics::body_to_earth(x).transpose();
  const Eigen::Vector3d g_b = c_be * Eigen::Vector3d(0.0, 0.0, models::kStandardGravityMps2);
  // Inertial acceleration of the CG in body axes.
  const Eigen::Vector3d a_cg = vdot + omega.cross(v);

  std::vector<CutLoads> out;
  out.reserve(ac.load_stations.size());
  for (const auto& cut : ac.load_stations) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < ac.strips.size(); ++i) {
      const auto& st = ac.strips[i];
      if (ac.surfaces[static_cast<std::size_t>(st.surface)].first_strip != 0 ||
          st.span_position_m <= cut.y_m)
        continue;  // the wing is the first surface; right side outboard of the cut
      const Eigen::Vector3d& fi = ctx.aero_work.strip_force_b[i];
      f += fi;
      m += (ctx.aero_work.strip_position_b[i] - cut.point_b).cross(fi) +
           ctx.aero_work.strip_moment_b[i];
    }
    for (const auto& p : ac.propellers) {
      if (p.r_b.y() + ac.mass.properties.cg_b_m.y() <= cut.y_m) continue;
      const Eigen::Vector3d fp = ctx.record.thrust_n / static_cast<double>(ac.propellers.size()) *
                                 p.propeller.thrust_axis_b;
      f += fp;
      m += (p.r_b - cut.point_b).cross(fp);
    }
    for (const auto& mp : ac.wing_masses) {
      if (mp.y_m <= cut.y_m) continue;
      const Eigen::Vector3d r = mp.r_b + mp.shape_translation * eta;
      const Eigen::Vector3d a =
          a_cg + omega_dot.cross(r) + omega.cross(omega.cross(r)) + mp.shape_translation * eta_ddot;
      const Eigen::Vector3d fi = mp.mass_kg * (g_b - a);
      f += fi;
      m += (r - cut.point_b).cross(fi);
    }
    out.push_back({-f.z(), -m.x(), m.y()});
  }
  return out;
}

}  // namespace hale::sim
