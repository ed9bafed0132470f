// Trim of the shipped aircraft, and a free flight from trim with controls held: the equilibrium
// must be a real one (residual) and the simulator must keep it (no drift of altitude or pitch).
#include "sim/trim.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "test_aircraft.hpp"

namespace hale::sim {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kResidualLimit = 1e-8;
constexpr double kAltitudeHoldM = 1e-3;
constexpr double kPitchHoldDeg = 0.01;
constexpr double kLateralRoundOffDeg = 1e-6;

TEST(Trim, ShippedAircraftTrimsLevelAtTakeoffSpeed) {
  const Dynamics d(testing::shipped_aircraft());
  const TrimResult t = trim(d, {10.0, 100.0, 0.0});
  ASSERT_TRUE(t.converged) << t.reason;
  EXPECT_LT(t.residual_norm, kResidualLimit);
  // The equilibrium holds in the full right-hand side, not only in the trim's own residual.
  DynamicsContext ctx = d.make_context();
  Eigen::VectorXd xdot(d.layout().size());
  d.derivative(0.0, t.state, t.inputs, ctx, xdot);
  EXPECT_LT(xdot.segment<3>(StateLayout::kVelocity).norm(), 1e-7);
  EXPECT_LT(xdot.segment<3>(StateLayout::kRate).norm(), 1e-7);
  EXPECT_LT(xdot.segment(d.layout().eta_dot(), d.layout().n_modes()).norm(), 1e-6);
  // Lift balances weight: C_L = W / (q S) at gamma = 0 (thrust is nearly along the velocity).
  const auto& ac = d.aircraft();
  const double qs = 0.5 * 1.225 * 100.0 * ac.reference.area_m2;
  const auto c = aircraft_coefficients(d, t.state, {});
  EXPECT_NEAR(c.cl, ac.mass.properties.mass_kg * 9.80665 / qs, 0.02);
  // Pitch balance: the aerodynamic moment cancels the propellers' moment about the CG.
  const double qsc = qs * ac.reference.chord_m;
  EXPECT_NEAR((ctx.record.aero.moment_b.y() + ctx.record.propulsion_moment_b.y()) / qsc, 0.0, 1e-9);
  EXPECT_NEAR(c.cm, -ctx.record.propulsion_moment_b.y() / qsc, 1e-6);
  EXPECT_LT(t.cm_alpha_per_rad, 0.0) << "statically stable";
  EXPECT_LT(t.cm_q_per_rad, 0.0) << "pitch damping";
}

TEST(Trim, ImpossibleTrimSaysWhy) {
  // Far below stall speed the wing cannot carry the aircraft.
  const Dynamics d(testing::shipped_aircraft());
  const TrimResult t = trim(d, {4.0, 100.0, 0.0});
  EXPECT_FALSE(t.converged);
  EXPECT_FALSE(t.reason.empty());
}

TEST(Trim, FreeFlightFromTrimWithHeldControlsStaysAtTrim) {
  const Scenario sc = load_scenario(testing::source_path("data/scenarios/trim-hold.yaml"),
                                    {{"scenario.timeline.end_s", "10"}});
  const SimulationResult r = simulate(sc);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  const Eigen::VectorXd h = r.column("altitude_m");
  const Eigen::VectorXd pitch = r.column("pitch_deg");
  ASSERT_GT(h.size(), 10);
  EXPECT_NEAR(r.end_time_s, 10.0, 1e-9);
  EXPECT_LT((h.array() - h(0)).abs().maxCoeff(), kAltitudeHoldM);
  EXPECT_LT((pitch.array() - pitch(0)).abs().maxCoeff(), kPitchHoldDeg);
  // Symmetric flight: the lateral states stay at zero (round-off level; a 0.01 deg aileron
  // would give tenths of a degree here).
  EXPECT_LT(r.column("roll_deg").cwiseAbs().maxCoeff(), kLateralRoundOffDeg);
  EXPECT_LT(r.column("yaw_rate_dps").cwiseAbs().maxCoeff(), kLateralRoundOffDeg);
  EXPECT_LT(r.column("beta_deg").cwiseAbs().maxCoeff(), kLateralRoundOffDeg);
  EXPECT_NEAR(r.trim.pitch_rad / kDeg, pitch(0), 1e-9);
}

}  // namespace
}  // namespace hale::sim
