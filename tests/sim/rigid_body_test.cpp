// The rigid-body equations (Eq. 13) against conservation laws and an analytic trajectory: the
// shipped aircraft with its aerodynamic surfaces and propellers removed is a free rigid body in
// uniform gravity (gravity acts at the CG, so the rotation is torque-free).
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "sim/cvode_integrator.hpp"
#include "sim/dynamics.hpp"
#include "test_aircraft.hpp"

namespace hale::sim {
namespace {

constexpr double kConservationTolerance = 1e-8;  // relative drift over the run

std::shared_ptr<const models::Aircraft> free_body() {
  auto ac = std::make_shared<models::Aircraft>(*testing::shipped_aircraft());
  ac->surfaces.clear();
  ac->strips.clear();
  models::stack_strip_shapes(*ac);
  ac->propellers.clear();
  ac->aero.fuselage_drag_area_m2 = 0.0;
  // A tri-axial body so that the rotation is genuinely three-dimensional.
  Eigen::Matrix3d inertia;
  inertia << 300.0, 0.0, -10.0, 0.0, 150.0, 0.0, -10.0, 0.0, 420.0;
  ac->mass.properties.inertia_cg_kgm2 = inertia;
  ac->mass.inertia_inverse = inertia.inverse();
  return ac;
}

Eigen::VectorXd integrate(const Dynamics& d, Eigen::VectorXd x, double t_end) {
  DynamicsContext ctx = d.make_context();
  ControlInputs u;
  IntegratorOptions opt;
  opt.method = IntegrationMethod::kAdams;
  opt.relative_tolerance = 1e-13;
  opt.absolute_tolerance = 1e-13;
  opt.max_steps_per_call = 1000000;
  CvodeIntegrator integ(
      d.layout().size(),
      [&](double t, const Eigen::Ref<const Eigen::VectorXd>& xs, Eigen::Ref<Eigen::VectorXd> xd) {
        d.derivative(t, xs, u, ctx, xd);
        return 0;
      },
      opt);
  integ.reinitialise(0.0, x);
  double reached = 0.0;
  EXPECT_EQ(integ.advance(t_end, x, reached), "");
  return x;
}

TEST(RigidBody, TorqueFreeTumblingConservesEnergyAndAngularMomentum) {
  const Dynamics d(free_body());
  const auto& inertia = d.aircraft().mass.properties.inertia_cg_kgm2;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d.layout().size());
  x(StateLayout::kPosition + 2) = -1000.0;
  // A spin mainly about the major axis with cross rates: bounded attitude, coupled rates.
  x.segment<3>(StateLayout::kRate) << 0.15, -0.1, 1.5;
  const Eigen::Vector3d w0 = x.segment<3>(StateLayout::kRate);
  const double energy0 = 0.5 * w0.dot(inertia * w0);
  const Eigen::Vector3d h0_e = Dynamics::body_to_earth(x) * (inertia * w0);
  const Eigen::VectorXd x1 = integrate(d, x, 10.0);
  const Eigen::Vector3d w1 = x1.segment<3>(StateLayout::kRate);
  const double energy1 = 0.5 * w1.dot(inertia * w1);
  const Eigen::Vector3d h1_e = Dynamics::body_to_earth(x1) * (inertia * w1);
  EXPECT_GT((w1 - w0).norm(), 1e-2) << "the test must exercise a rotation whose body rates change";
  EXPECT_LT(std::abs(energy1 - energy0) / energy0, kConservationTolerance);
  EXPECT_LT((h1_e - h0_e).norm() / h0_e.norm(), kConservationTolerance);
}

TEST(RigidBody, GravityOnlyFlightFollowsTheBallisticTrajectory) {
  const Dynamics d(free_body());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d.layout().size());
  x(StateLayout::kPosition + 2) = -500.0;
  x(StateLayout::kEuler + 1) = 0.2;  // pitched up, flying along the body x axis
  const double speed = 12.0;
  x(StateLayout::kVelocity) = speed;
  const double t = 4.0;
  const Eigen::VectorXd x1 = integrate(d, x, t);
  const double g = 9.80665;
  const double vx0 = speed * std::cos(0.2);
  const double vz0 = -speed * std::sin(0.2);  // NED: climbing is negative z
  EXPECT_NEAR(x1(StateLayout::kPosition), vx0 * t, 1e-7);
  EXPECT_NEAR(x1(StateLayout::kPosition + 2), -500.0 + vz0 * t + 0.5 * g * t * t, 1e-7);
  const Eigen::Vector3d v_e = Dynamics::body_to_earth(x1) * x1.segment<3>(StateLayout::kVelocity);
  EXPECT_NEAR(v_e.x(), vx0, 1e-8);
  EXPECT_NEAR(v_e.z(), vz0 + g * t, 1e-8);
  EXPECT_NEAR(x1(StateLayout::kEuler + 1), 0.2, 1e-12) << "no torque: the attitude stays";
}

}  // namespace
}  // namespace hale::sim
