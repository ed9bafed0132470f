// The unsteady strip aerodynamics in the simulator (aerodynamics.unsteady) against independent
// truths: in steady flow (the limit k -> 0) it is the quasi-steady model (trim and loads to 1e-9),
// its first response to a step in angle of attack is Wagner's phi(0+) = 1/2 of the steady one and
// to a gust Kuessner's psi(0) = 0, its apparent mass in plunge is the sum of pi rho b^2 over the
// strips, the lags settle where the strip model says, and the closed-loop takeoff flies with it.
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "common/error.hpp"
#include "models/aero_loads.hpp"
#include "models/unsteady_aero.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "sim/trim.hpp"
#include "test_aircraft.hpp"

namespace hale::sim {
namespace {

constexpr double kSteadyRelTol = 1e-9;        // the "trim unchanged to 1e-9"
constexpr double kWagnerInitial = 0.5;        // phi(0+) of thin-airfoil theory
constexpr double kInitialResponseTol = 0.03;  // lifting-line and polar curvature about phi(0+)

double relative(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// Loads of the state x (with its lag states as they are) and the derivative there.
struct Evaluation {
  models::AeroLoads loads;
  Eigen::Vector3d wing_force_b = Eigen::Vector3d::Zero();
  Eigen::VectorXd xdot;
};

Evaluation evaluate(const Dynamics& d, const Eigen::VectorXd& x, const ControlInputs& u,
                    const Eigen::Vector3d& wind_e = Eigen::Vector3d::Zero()) {
  DynamicsContext ctx = d.make_context();
  ctx.wind.uniform_e = wind_e;
  Evaluation e;
  e.xdot = Eigen::VectorXd::Zero(d.layout().size());
  d.derivative(0.0, x, u, ctx, e.xdot);
  e.loads = ctx.record.aero;
  const auto& wing = d.aircraft().surfaces.front();
  for (int j = wing.first_strip; j < wing.first_strip + wing.strip_count; ++j)
    e.wing_force_b += ctx.aero_work.strip_force_b[static_cast<std::size_t>(j)];
  return e;
}

// The quasi-steady state x extended by the unsteady model's lags, settled.
Eigen::VectorXd with_settled_lags(const Dynamics& unsteady, const Eigen::VectorXd& x_quasi_steady,
                                  const Eigen::Vector3d& wind_e) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(unsteady.layout().size());
  x.head(x_quasi_steady.size()) = x_quasi_steady;
  DynamicsContext ctx = unsteady.make_context();
  ctx.wind.uniform_e = wind_e;
  unsteady.settle_aero_lags(0.0, x, ctx);
  return x;
}

TEST(UnsteadyAero, LayoutNamesAndScalesTheLagStates) {
  const Dynamics qs(testing::shipped_aircraft());
  const Dynamics us(testing::shipped_unsteady_aircraft());
  const auto& ac = us.aircraft();
  const int n_lags = models::kUnsteadyStripStates * static_cast<int>(ac.strips.size()) + 1;
  EXPECT_EQ(qs.layout().aero_lag_count(), 0);
  ASSERT_EQ(us.layout().aero_lag_count(), n_lags);
  EXPECT_EQ(us.layout().size(), qs.layout().size() + n_lags);
  EXPECT_EQ(us.layout().aero_lags(), qs.layout().size())
      << "the quasi-steady states keep their places";
  const auto names = us.layout().names();
  const auto first = static_cast<std::size_t>(us.layout().aero_lags());
  EXPECT_EQ(names[first], "wing_strip01_wagner_lag_1_mps");
  EXPECT_EQ(names[first + 4], "wing_strip01_kuessner_lag_3_mps");
  EXPECT_EQ(names[first + 5 * 7 + 1], "wing_strip08_wagner_lag_2_mps");
  EXPECT_EQ(names.back(), "horizontal_tail_downwash_lag_rad");
  const Eigen::VectorXd scales = us.layout().tolerance_scales();
  EXPECT_EQ(scales(us.layout().aero_lags()), 1.0);
  EXPECT_EQ(scales(scales.size() - 1), 0.01);
}

TEST(UnsteadyAero, TrimEqualsTheQuasiSteadyTrim) {
  const Dynamics qs(testing::shipped_aircraft());
  const Dynamics us(testing::shipped_unsteady_aircraft());
  for (const TrimTarget target : {TrimTarget{10.0, 1.5, 0.0}, TrimTarget{10.0, 100.0, 0.0},
                                  TrimTarget{12.0, 50.0, 2.0 * std::numbers::pi / 180.0}}) {
    const TrimResult a = trim(qs, target);
    const TrimResult b = trim(us, target);
    ASSERT_TRUE(a.converged) << a.reason;
    ASSERT_TRUE(b.converged) << b.reason;
    EXPECT_LT(relative(b.alpha_rad, a.alpha_rad), kSteadyRelTol);
    EXPECT_LT(relative(b.elevator_rad, a.elevator_rad), kSteadyRelTol);
    EXPECT_LT(relative(b.motor_speed_rps, a.motor_speed_rps), kSteadyRelTol);
    EXPECT_LT(relative(b.tip_deflection_m, a.tip_deflection_m), kSteadyRelTol);
    const Eigen::Index n = a.state.size();
    EXPECT_LT((b.state.head(n) - a.state).cwiseAbs().maxCoeff(), kSteadyRelTol);
    EXPECT_LT(relative(b.cm_alpha_per_rad, a.cm_alpha_per_rad), 1e-6);
    EXPECT_LT(relative(b.cl_alpha_per_rad, a.cl_alpha_per_rad), 1e-6);
    // The lags have settled: the trim is an equilibrium of the whole unsteady state.
    const Evaluation e = evaluate(us, b.state, b.inputs);
    const auto lags = e.xdot.segment(us.layout().aero_lags(), us.layout().aero_lag_count());
    EXPECT_LT(lags.cwiseAbs().maxCoeff(), 1e-9);
  }
}

// Steady flow away from trim too: another angle of attack, a deflected elevator and aileron, a
// steady uniform wind, a deformed wing; loads equal the quasi-steady ones.
TEST(UnsteadyAero, SteadyLoadsEqualTheQuasiSteadyLoads) {
  const Dynamics qs(testing::shipped_aircraft());
  const Dynamics us(testing::shipped_unsteady_aircraft());
  const TrimResult t = trim(qs, {10.0, 20.0, 0.0});
  ASSERT_TRUE(t.converged) << t.reason;
  Eigen::VectorXd x = t.state;
  x(StateLayout::kVelocity + 2) += 0.4;  // about 2 deg more angle of attack
  x(qs.layout().actuator(models::Control::kElevator)) += 0.05;
  x(qs.layout().actuator(models::Control::kAileron)) = 0.03;
  x.segment(qs.layout().eta(), qs.layout().n_modes()).array() += 0.02;
  const Eigen::Vector3d wind_e(1.0, 0.3, -0.2);
  const Evaluation a = evaluate(qs, x, t.inputs, wind_e);
  const Eigen::VectorXd xu = with_settled_lags(us, x, wind_e);
  const Evaluation b = evaluate(us, xu, t.inputs, wind_e);
  const double force_scale = a.loads.force_b.norm();
  EXPECT_LT((b.loads.force_b - a.loads.force_b).norm() / force_scale, kSteadyRelTol);
  EXPECT_LT((b.loads.moment_b - a.loads.moment_b).norm() / (force_scale * 1.0), kSteadyRelTol);
  EXPECT_LT((b.loads.modal_force - a.loads.modal_force).norm() / a.loads.modal_force.norm(),
            kSteadyRelTol);
  EXPECT_LT(std::abs(b.loads.tail_downwash_rad - a.loads.tail_downwash_rad), kSteadyRelTol);
}

// A step in angle of attack (the aircraft turned nose up in its own path, lags as they were):
// the wing's circulatory lift responds at first with phi(0+) = 1/2 of its steady change. The
// apparent mass adds nothing (no rates); the lags settled give the steady change exactly.
TEST(UnsteadyAero, StepInAngleOfAttackStartsAtHalfTheSteadyLift) {
  const Dynamics us(testing::shipped_unsteady_aircraft());
  const TrimResult t = trim(us, {10.0, 100.0, 0.0});
  ASSERT_TRUE(t.converged) << t.reason;
  const double dalpha = 0.2 * std::numbers::pi / 180.0;
  Eigen::VectorXd x = t.state;
  const double a = t.alpha_rad + dalpha;
  x(StateLayout::kVelocity) = t.tas_mps * std::cos(a);
  x(StateLayout::kVelocity + 2) = t.tas_mps * std::sin(a);
  const Evaluation before = evaluate(us, t.state, t.inputs);
  const Evaluation step = evaluate(us, x, t.inputs);
  DynamicsContext ctx = us.make_context();
  us.settle_aero_lags(0.0, x, ctx);
  const Evaluation settled = evaluate(us, x, t.inputs);
  const double initial = (step.wing_force_b - before.wing_force_b).z();
  const double steady = (settled.wing_force_b - before.wing_force_b).z();
  ASSERT_LT(steady, 0.0) << "more lift (body z up)";
  std::printf("[ measured ] wing lift after an angle-of-attack step: %.4f of the steady change\n",
              initial / steady);
  EXPECT_NEAR(initial / steady, kWagnerInitial, kInitialResponseTol);
}

// A uniform upward wind step: Kuessner's psi(0) = 0, so the wing's lift does not move at first;
// settled, it rises by the quasi-steady amount.
TEST(UnsteadyAero, GustStepStartsWithNoLift) {
  const Dynamics qs(testing::shipped_aircraft());
  const Dynamics us(testing::shipped_unsteady_aircraft());
  const TrimResult t = trim(us, {10.0, 100.0, 0.0});
  ASSERT_TRUE(t.converged) << t.reason;
  const Eigen::Vector3d up_e(0.0, 0.0, -0.1);
  const Evaluation before = evaluate(us, t.state, t.inputs);
  const Evaluation step = evaluate(us, t.state, t.inputs, up_e);
  DynamicsContext ctx = us.make_context();
  ctx.wind.uniform_e = up_e;
  Eigen::VectorXd x = t.state;
  us.settle_aero_lags(0.0, x, ctx);
  const Evaluation settled = evaluate(us, x, t.inputs, up_e);
  const Eigen::Index n = qs.layout().size();
  const Evaluation quasi_steady = evaluate(qs, t.state.head(n), t.inputs, up_e);
  const Evaluation quasi_steady_before = evaluate(qs, t.state.head(n), t.inputs);
  const double steady = (settled.wing_force_b - before.wing_force_b).z();
  const double initial = (step.wing_force_b - before.wing_force_b).z();
  ASSERT_LT(steady, 0.0);
  std::printf("[ measured ] wing lift after a gust step: %.4f of the steady change\n",
              initial / steady);
  EXPECT_LT(std::abs(initial / steady), 0.02) << "only the drag and the airspeed move at first";
  EXPECT_NEAR(steady, (quasi_steady.wing_force_b - quasi_steady_before.wing_force_b).z(),
              kSteadyRelTol * before.wing_force_b.norm());
}

// Uniform plunge acceleration of every horizontal strip: an apparent mass of pi rho b^2 per unit
// span (Theodorsen), so the z-z entry per unit density is the sum of pi b^2 w over those strips
// (the fin's normal is horizontal and adds nothing).
TEST(UnsteadyAero, ApparentMassInPlungeIsPiRhoBSquaredPerSpan) {
  const auto& ac = *testing::shipped_unsteady_aircraft();
  const Eigen::MatrixXd m = models::apparent_mass_per_density(ac);
  ASSERT_EQ(m.rows(), 6 + ac.n_modes);
  double expected = 0.0;
  for (const auto& st : ac.strips) {
    const double b = 0.5 * st.chord_m;
    expected +=
        std::numbers::pi * b * b * (st.area_m2 / st.chord_m) * st.normal_b.z() * st.normal_b.z();
  }
  EXPECT_NEAR(m(2, 2), expected, 1e-12 * expected);
  EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-12 * m.cwiseAbs().maxCoeff());
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues();
  EXPECT_GT(ev.minCoeff(), -1e-12 * ev.maxCoeff()) << "positive semi-definite";
  // The quasi-steady aircraft has none.
  EXPECT_EQ(models::apparent_mass_per_density(*testing::shipped_aircraft()).norm(), 0.0);
}

// The flag is a boolean, and the unsteady model needs the downwash surface behind its source
// (the wake's travel distance); both errors name the key and the value.
TEST(UnsteadyAero, BadFlagAndDownwashOrderAreNamed) {
  const auto path = testing::source_path("data/hale/aircraft.yaml");
  const auto message = [&](const Overrides& o) {
    try {
      (void)models::load_aircraft(path, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string bad_flag = message({{"aerodynamics.unsteady", "3"}});
  EXPECT_NE(bad_flag.find("aerodynamics.unsteady"), std::string::npos) << bad_flag;
  EXPECT_NE(bad_flag.find("3"), std::string::npos) << bad_flag;
  // The tail moved ahead of the wing: fine quasi-steady, refused unsteady.
  const Overrides tail_ahead = {{"surfaces.1.stations.0.x_le_m", "3.0"},
                                {"surfaces.1.stations.1.x_le_m", "3.0"}};
  EXPECT_EQ(message(tail_ahead), "");
  Overrides unsteady_tail_ahead = tail_ahead;
  unsteady_tail_ahead.push_back({"aerodynamics.unsteady", "true"});
  const std::string order = message(unsteady_tail_ahead);
  EXPECT_NE(order.find("aerodynamics.downwash.surface"), std::string::npos) << order;
  EXPECT_NE(order.find("behind its downwash source"), std::string::npos) << order;
}

// The nominal closed-loop takeoff with the unsteady model (the shipped aircraft stays
// quasi-steady): it completes, and the unsteady terms move the end altitude by little.
TEST(UnsteadyAero, TakeoffFliesWithTheUnsteadyModel) {
  const auto path = testing::source_path("data/scenarios/takeoff.yaml");
  const SimulationResult a = simulate(load_scenario(path));
  const SimulationResult b =
      simulate(load_scenario(path, {{"aircraft.aerodynamics.unsteady", "true"}}));
  ASSERT_EQ(a.status, RunStatus::kOk) << a.reason;
  ASSERT_EQ(b.status, RunStatus::kOk) << b.reason;
  const auto ha = a.column("altitude_m");
  const auto hb = b.column("altitude_m");
  std::printf("[ measured ] end altitude: quasi-steady %.4f m, unsteady %.4f m\n",
              ha(ha.size() - 1), hb(hb.size() - 1));
  EXPECT_GE(hb(hb.size() - 1), 5.0);
  EXPECT_LE(hb(hb.size() - 1), 9.0);
  EXPECT_NEAR(hb(hb.size() - 1), ha(ha.size() - 1), 0.5);
}

}  // namespace
}  // namespace hale::sim
