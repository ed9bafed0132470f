// The 1-cos gust is frozen in space: each strip meets it at its own position, so the tail meets it
// later than the wing by their distance over the airspeed.
#include <gtest/gtest.h>

#include "sim/dynamics.hpp"
#include "sim/trim.hpp"
#include "test_aircraft.hpp"

namespace hale::sim {
namespace {

TEST(GustPenetration, TailMeetsTheGustDistanceOverAirspeedAfterTheWing) {
  const Dynamics d(testing::shipped_aircraft());
  const auto& ac = d.aircraft();
  const TrimResult t = trim(d, {10.0, 100.0, 0.0});
  ASSERT_TRUE(t.converged) << t.reason;
  DynamicsContext ctx = d.make_context();
  models::GustParams g;
  g.gradient_m = 10.0;
  g.amplitude_mps = 1.0;
  g.direction_e = -Eigen::Vector3d::UnitZ();
  ctx.wind.gust = g;
  Eigen::VectorXd x = t.state;
  start_gust(d, x, ctx);
  // Indices of the wing root strip and a tail strip.
  const auto& wing = ac.surfaces[0];
  const int wing_strip = wing.first_strip + wing.strip_count / 2;
  const int tail_strip = ac.surfaces[1].first_strip;
  const Eigen::Vector3d v_e = Dynamics::body_to_earth(x) * x.segment<3>(StateLayout::kVelocity);
  const double dt = 1e-4;
  double onset_wing = -1.0, onset_tail = -1.0;
  Eigen::VectorXd xdot(d.layout().size());
  for (int k = 0; k < 20000 && onset_tail < 0.0; ++k) {
    const double time = k * dt;
    Eigen::VectorXd xk = x;
    xk.segment<3>(StateLayout::kPosition) += v_e * time;  // straight flight at trim
    d.derivative(time, xk, t.inputs, ctx, xdot);
    if (onset_wing < 0.0 && ctx.wind_b[static_cast<std::size_t>(wing_strip)].norm() > 0.0)
      onset_wing = time;
    if (onset_tail < 0.0 && ctx.wind_b[static_cast<std::size_t>(tail_strip)].norm() > 0.0)
      onset_tail = time;
  }
  ASSERT_GE(onset_wing, 0.0);
  ASSERT_GE(onset_tail, 0.0);
  const Eigen::Matrix3d c_eb = Dynamics::body_to_earth(x);
  const double distance = (c_eb * (ac.strips[static_cast<std::size_t>(wing_strip)].r_b -
                                   ac.strips[static_cast<std::size_t>(tail_strip)].r_b))
                              .x();
  EXPECT_NEAR(onset_tail - onset_wing, distance / v_e.x(), 2.0 * dt);
}

}  // namespace
}  // namespace hale::sim
