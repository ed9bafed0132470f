// Strip aerodynamics against lifting-line theory and symmetry.
#include <gtest/gtest.h>

#include <numbers>

#include "models/aero_loads.hpp"
#include "sim/dynamics.hpp"
#include "test_aircraft.hpp"

namespace hale::sim {
namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kLiftTolerance = 5e-3;  // relative

// The shipped wing alone, untwisted and rigid, far from the ground.
std::shared_ptr<models::Aircraft> wing_alone() {
  auto ac = std::make_shared<models::Aircraft>(*testing::shipped_aircraft());
  ac->surfaces.resize(1);
  ac->strips.resize(static_cast<std::size_t>(ac->surfaces[0].strip_count));
  ac->propellers.clear();
  ac->aero.fuselage_drag_area_m2 = 0.0;
  ac->aero.ground_effect = false;
  for (auto& s : ac->strips) {
    s.shape_translation.setZero();
    s.shape_rotation.setZero();
    // Remove the twist: chord along body x, normal along the strip's own z.
    s.chord_b = Eigen::Vector3d::UnitX();
    s.normal_b = s.chord_b.cross(s.span_b);
    s.control = models::Control::kNone;
  }
  models::stack_strip_shapes(*ac);
  return ac;
}

TEST(StripAero, RigidUntwistedWingMatchesTheFiniteSpanLiftSlope) {
  const auto ac = wing_alone();
  const auto& surf = ac->surfaces[0];
  const auto& polar = ac->polars[static_cast<std::size_t>(surf.polar)];
  const double a0 = polar.lift_slope_per_rad();
  const double alpha0 = polar.zero_lift_alpha_rad();
  // Prandtl's lifting line with an efficiency factor: CL = a0 (alpha - alpha0) / (1 + a0 / (pi e
  // AR)).
  const double kappa = surf.induced_factor;
  EXPECT_NEAR(kappa, 1.0 / (kPi * 0.95 * surf.aspect_ratio), 1e-12);
  std::vector<double> zeros(static_cast<std::size_t>(ac->n_modes), 0.0);
  models::AeroWorkspace work;
  work.resize(ac->strips.size());
  models::AeroLoads loads;
  loads.modal_force = Eigen::VectorXd::Zero(ac->n_modes);
  for (double alpha_deg : {-1.0, 0.5, 2.0}) {
    const double alpha = alpha_deg * kPi / 180.0;
    models::AeroState s;
    const double v = 10.0;
    s.v_b = {v * std::cos(alpha), 0.0, v * std::sin(alpha)};
    s.eta = zeros.data();
    s.eta_dot = zeros.data();
    models::compute_aero_loads(*ac, s, {}, work, loads);
    const double qs = 0.5 * 1.225 * v * v * surf.area_m2;
    const Eigen::Vector3d lift_dir(std::sin(alpha), 0.0, -std::cos(alpha));
    const double cl = loads.force_b.dot(lift_dir) / qs;
    const double cd = -loads.force_b.dot(s.v_b.normalized()) / qs;
    const double expected = a0 * (alpha - alpha0) / (1.0 + a0 * kappa);
    EXPECT_NEAR(cl / expected, 1.0, kLiftTolerance) << "alpha " << alpha_deg << " deg";
    // The induced drag of the tilted lift is CL^2 / (pi e AR) on top of the profile drag.
    const double profile = polar.at(alpha - kappa * cl).cd;
    EXPECT_NEAR(cd - profile, cl * cl * kappa, 0.03 * cl * cl * kappa + 2e-5)
        << "alpha " << alpha_deg;
    EXPECT_NEAR(loads.force_b.y(), 0.0, 1e-9 * qs) << "symmetric wing, no side force";
    EXPECT_NEAR(loads.moment_b.x(), 0.0, 1e-9 * qs) << "symmetric wing, no rolling moment";
  }
}

TEST(StripAero, GroundEffectRaisesTheLiftSlope) {
  auto ac = wing_alone();
  ac->aero.ground_effect = true;
  std::vector<double> zeros(static_cast<std::size_t>(ac->n_modes), 0.0);
  models::AeroWorkspace work;
  work.resize(ac->strips.size());
  models::AeroLoads near, far;
  near.modal_force = far.modal_force = Eigen::VectorXd::Zero(ac->n_modes);
  models::AeroState s;
  s.v_b = {10.0, 0.0, 0.3};
  s.eta = zeros.data();
  s.eta_dot = zeros.data();
  s.cg_height_m = 1.5;
  models::compute_aero_loads(*ac, s, {}, work, near);
  s.cg_height_m = 500.0;
  models::compute_aero_loads(*ac, s, {}, work, far);
  EXPECT_LT(near.force_b.z(), far.force_b.z())
      << "more lift (more negative z force) near the ground";
  EXPECT_NEAR(models::ground_effect_factor(1e9, 27.0), 1.0, 1e-12);
  const double x = 16.0 * 1.5 / 27.0;
  EXPECT_NEAR(models::ground_effect_factor(1.5, 27.0), x * x / (1 + x * x), 1e-15);
}

}  // namespace
}  // namespace hale::sim
