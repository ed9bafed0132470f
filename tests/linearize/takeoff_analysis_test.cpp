// The written analysis problem and the reduced model, each against an independent computation:
// - the problem file loads in the IQC engine, and the engine's nominal gain (its Lyapunov
//   Gramian) equals the adjoint Gramian value computed here;
// - the reduced model's response to test inputs stays within the reported error envelope of the
//   full model's response (simulations against the Gramian bound);
// - the wind scaling covers every gust of the campaign (time-domain quadrature of the gusts);
// - the IQC bound of the unreduced export agrees with the order-12 model's within 1 %;
// - the unsteady model projected onto its lag shapes follows the full model (simulations).
#include "linearize/takeoff_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include "iqc/analysis.hpp"
#include "iqc/gramian.hpp"
#include "iqc/problem_file.hpp"
#include "linearize_test_support.hpp"
#include "models/gust.hpp"
#include "sim/scenario.hpp"
#include "tests/support/scratch.hpp"

namespace hale::linearize {
namespace {

using testing::doublet;
using testing::one_minus_cos;

constexpr double kGainRelTol = 1e-4;  // two integrators of the same Gramian
constexpr int kAnalysisOrder = 16;

const std::string& takeoff_file() {
  static const std::string f = testing::source_path("data/scenarios/takeoff.yaml");
  return f;
}

const TakeoffAnalysis& analysis(TakeoffAnalysisSettings* settings_out = nullptr) {
  static TakeoffAnalysisSettings settings = [] {
    TakeoffAnalysisSettings s;
    s.order = kAnalysisOrder;
    s.wind.campaign_file = campaign_for_scenario(takeoff_file());
    return s;
  }();
  static const TakeoffAnalysis a = analyse_takeoff(sim::load_scenario(takeoff_file()), settings);
  if (settings_out != nullptr) *settings_out = settings;
  return a;
}

// The responses of a full and a reduced model to the same input, integrated with breakpoints at
// the test pulses' edges (the doublet from 6 s, the 1 - cos pulse from 8 s).
template <class Input>
std::pair<LinearResponse, LinearResponse> full_and_reduced(const iqc::LtvSystem& full,
                                                           const iqc::LtvSystem& reduced,
                                                           const Input& input,
                                                           const std::vector<double>& times) {
  LinearSimulationOptions so;
  so.breakpoints = {6.0, 7.0, 8.0};
  return {simulate_linear(full, input, times, so), simulate_linear(reduced, input, times, so)};
}

TEST(TakeoffAnalysis, ProblemFileLoadsAndItsNominalGainIsTheGramianValue) {
  TakeoffAnalysisSettings s;
  const TakeoffAnalysis& a = analysis(&s);
  ASSERT_TRUE(a.ok) << a.reason;
  EXPECT_EQ(a.reduced.models.front().nx(), kAnalysisOrder);
  const auto dir = hale::testing::scratch_root() / "hale_linearize_problem";
  std::filesystem::remove_all(dir);
  write_takeoff_analysis(a, s, dir.string());
  const iqc::LoadedProblem lp = iqc::load_problem((dir / "problem.yaml").string());
  const iqc::AnalysisProblem& p = lp.problem;
  EXPECT_EQ(p.nw, 1);
  EXPECT_EQ(p.nv, 1);
  EXPECT_DOUBLE_EQ(p.horizon.t0_s, 5.0);
  EXPECT_DOUBLE_EQ(p.horizon.tf_s, 15.0);
  EXPECT_NEAR(p.disturbance_norm, a.wind.l2_norm, 1e-12);
  ASSERT_EQ(p.plant.input_names.size(), 2u);
  EXPECT_EQ(p.plant.input_names[1], "wind_down_mps");
  EXPECT_EQ(p.plant.output_names[1], "e_altitude_m");
  // The engine's nominal gain: its own Lyapunov-equation Gramian of the loaded file.
  const iqc::NominalGain ng = iqc::nominal_gain_euclidean(p.plant, {p.nw, p.nd(), p.nv, p.ne()},
                                                          p.horizon, iqc::MatrixOdeOptions{});
  ASSERT_TRUE(ng.gramian.ok) << ng.gramian.reason;
  EXPECT_TRUE(std::isfinite(ng.gamma));
  EXPECT_GT(ng.gamma, 0.0);
  EXPECT_NEAR(ng.gamma, a.nominal_gain.gain, kGainRelTol * a.nominal_gain.gain);
}

// The IQC bound of the unreduced export (what a user gets without --order) agrees with that of
// the order-12 model within their reduction error: on the stiff, badly scaled full model an
// absolute tolerance tied to the size of the multiplier once gave five times the bound (b = 0.1:
// 16.8 against 3.10).
TEST(TakeoffAnalysis, UnreducedBoundAgreesWithTheReducedOne) {
  constexpr double kModelsAgree = 0.01;  // bounds of the two models (reduction error 0.35 %)
  auto bound_of = [](int order, const std::string& name) {
    TakeoffAnalysisSettings s;
    s.order = order;
    s.wind.campaign_file = campaign_for_scenario(takeoff_file());
    const TakeoffAnalysis a = analyse_takeoff(sim::load_scenario(takeoff_file()), s);
    EXPECT_TRUE(a.ok) << a.reason;
    const auto dir = hale::testing::scratch_root() / name;
    std::filesystem::remove_all(dir);
    write_takeoff_analysis(a, s, dir.string());
    iqc::AnalysisProblem p = iqc::load_problem((dir / "problem.yaml").string()).problem;
    p.uncertainty.set_bound(0.1);
    p.settings.optimizer.threads = 2;
    return iqc::analyse(p);
  };
  const iqc::AnalysisResult full = bound_of(0, "hale_unreduced_bound");
  const iqc::AnalysisResult reduced = bound_of(12, "hale_order12_bound");
  ASSERT_TRUE(full.feasible) << full.reason;
  ASSERT_TRUE(reduced.feasible) << reduced.reason;
  EXPECT_GE(full.gamma, full.nominal_gamma);
  EXPECT_GE(full.gamma, full.sampled_lower);
  EXPECT_NEAR(full.gamma, reduced.gamma, kModelsAgree * reduced.gamma);
  EXPECT_TRUE(full.warning.empty()) << full.warning;
  std::printf("[ measured ] b = 0.1: unreduced %.6f (%ld solves, %.1f s), order 12 %.6f\n",
              full.gamma, full.riccati_solves, full.seconds, reduced.gamma);
}

// The reduced model's e, simulated beside the full model's for a doublet on w, a 1 - cos pulse
// on d and both, stays within the reported error envelope times the input's L2 norm.
void expect_response_within_reported_error(const TakeoffAnalysis& a) {
  EXPECT_GT(a.reduction.error_envelope, 0.0);
  // The envelope of the full model at T is its final-time gain from [w; d]: two methods.
  const int w = a.loop.models.front().input(loop_channel::kW);
  const int d = a.loop.models.front().input(a.wind.channel_name);
  const int e = a.loop.models.front().output(loop_channel::kE);
  const GainResult full_wd = final_time_gain(to_ltv_system(a.loop), {w, d}, {e}, a.t0_s, a.tf_s);
  ASSERT_TRUE(full_wd.ok);
  EXPECT_NEAR(a.reduction.full_final, full_wd.gain, kGainRelTol * full_wd.gain);

  std::vector<double> times;
  for (int k = 0; k <= 1000; ++k) times.push_back(a.t0_s + 0.01 * k);
  const iqc::LtvSystem full = to_ltv_system(a.loop), reduced = to_ltv_system(a.reduced);
  struct Case {
    double w_amplitude_rad, d_amplitude_mps;
  };
  for (const Case c : {Case{0.01, 0.0}, Case{0.0, 0.3}, Case{0.02, 0.5}}) {
    const auto input = [&](double t) {
      Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
      u(w) = c.w_amplitude_rad * doublet(t, 6.0, 1.0);
      u(d) = c.d_amplitude_mps * one_minus_cos(t, 8.0, 3.0);
      return u;
    };
    const auto [rf, rr] = full_and_reduced(full, reduced, input, times);
    ASSERT_TRUE(rf.ok && rr.ok);
    // ||u||_2 of the two pulses: doublet a^2 * 2 s, 1 - cos pulse 3/8 a^2 * 3 s.
    const double norm = std::sqrt(c.w_amplitude_rad * c.w_amplitude_rad * 2.0 +
                                  c.d_amplitude_mps * c.d_amplitude_mps * 3.0 * 3.0 / 8.0);
    const double bound = a.reduction.error_envelope * norm;
    const double worst = (rf.outputs.col(e) - rr.outputs.col(e)).cwiseAbs().maxCoeff();
    EXPECT_LE(worst, bound * (1.0 + 1e-6))
        << "w " << c.w_amplitude_rad << ", d " << c.d_amplitude_mps;
    EXPECT_GT(rf.outputs.col(e).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(TakeoffAnalysis, ReducedResponseStaysWithinTheReportedError) {
  const TakeoffAnalysis& a = analysis();
  ASSERT_TRUE(a.ok) << a.reason;
  ASSERT_FALSE(a.plan.fast.empty());
  expect_response_within_reported_error(a);
}

// The balanced reduction (one constant projection over the horizon, weak coordinates
// residualised) keeps the altitude, which e reads, as a state, so that e has no feedthrough;
// its reduced model is stable wherever the full one is, and its response stays within its
// reported error.
TEST(TakeoffAnalysis, BalancedReductionKeepsEWithoutFeedthroughAndMeetsItsReportedError) {
  TakeoffAnalysisSettings s;
  s.order = 12;
  s.reduction = ReductionMethod::kBalancedResidualised;
  s.wind.campaign_file = campaign_for_scenario(takeoff_file());
  const TakeoffAnalysis a = analyse_takeoff(sim::load_scenario(takeoff_file()), s);
  ASSERT_TRUE(a.ok) << a.reason;
  EXPECT_EQ(a.reduced.models.front().nx(), 12);
  EXPECT_EQ(a.balanced.physical_states, std::vector<std::string>{"plant.z_e_m"});
  EXPECT_EQ(a.balanced.grid_times_unstable, 0);
  const int e = a.reduced.models.front().output(loop_channel::kE);
  for (const StateSpace& m : a.reduced.models) EXPECT_EQ(m.d.row(e).cwiseAbs().maxCoeff(), 0.0);
  expect_response_within_reported_error(a);
}

// The unsteady model's lag groups projected onto their spanwise shapes (order 45 of 129: the
// shapes alone, no other group residualised): the projected model's e, simulated, follows the
// full model's for a 1 - cos gust and a doublet on the disk input within 1 % of its peak.
TEST(TakeoffAnalysis, LagShapesOfTheUnsteadyModelKeepItsResponse) {
  TakeoffAnalysisSettings s;
  s.order = 45;
  s.wind.campaign_file = campaign_for_scenario(takeoff_file());
  const TakeoffAnalysis a = analyse_takeoff(
      sim::load_scenario(takeoff_file(), {{"aircraft.aerodynamics.unsteady", "true"}}), s);
  ASSERT_TRUE(a.ok) << a.reason;
  ASSERT_FALSE(a.lag_shapes.empty());
  EXPECT_EQ(a.loop.models.front().nx(), 129);
  EXPECT_EQ(a.reduced.models.front().nx(), 45);
  EXPECT_TRUE(a.plan.fast.empty()) << "only the shapes reduce the model";
  const int w = a.loop.models.front().input(loop_channel::kW);
  const int d = a.loop.models.front().input(a.wind.channel_name);
  const int e = a.loop.models.front().output(loop_channel::kE);
  std::vector<double> times;
  for (int k = 0; k <= 1000; ++k) times.push_back(a.t0_s + 0.01 * k);
  const iqc::LtvSystem full = to_ltv_system(a.loop), reduced = to_ltv_system(a.reduced);
  for (const bool gust : {true, false}) {
    const auto input = [&](double t) {
      Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
      if (gust)
        u(d) = 0.5 * one_minus_cos(t, 8.0, 3.0);
      else
        u(w) = 0.02 * doublet(t, 6.0, 1.0);
      return u;
    };
    const auto [rf, rr] = full_and_reduced(full, reduced, input, times);
    ASSERT_TRUE(rf.ok && rr.ok);
    const double peak = rf.outputs.col(e).cwiseAbs().maxCoeff();
    const double worst = (rf.outputs.col(e) - rr.outputs.col(e)).cwiseAbs().maxCoeff();
    EXPECT_GT(peak, 0.0);
    EXPECT_LT(worst, 0.01 * peak) << (gust ? "gust" : "doublet");
    std::printf("[ measured ] lag shapes, %s: largest |e_full - e_shapes| %.3g of peak %.3g m\n",
                gust ? "gust" : "doublet", worst, peak);
  }
}

TEST(TakeoffAnalysis, WindNormCoversEveryGustOfTheCampaign) {
  const TakeoffAnalysis& a = analysis();
  ASSERT_TRUE(a.ok) << a.reason;
  // data/campaigns/takeoff.yaml: E_g = 1.2, V_to = 10 +- 1 m/s, H from 5 to 35 m.
  EXPECT_DOUBLE_EQ(a.wind.energy_m3ps2, 1.2);
  EXPECT_DOUBLE_EQ(a.wind.airspeed_mps, 9.0);
  for (double v : {9.0, 10.0, 11.0})
    for (double h : {5.0, 20.0, 35.0}) {
      // Time-domain energy of the gust met at v, by quadrature of u(t)^2 over its 2H / v.
      const double amp = models::gust_amplitude_for_energy(1.2, h);
      const int n = 20000;
      const double dt = 2.0 * h / v / n;
      double energy = 0.0;
      for (int i = 0; i < n; ++i) {
        const double u = models::one_minus_cosine_velocity(h, amp, v * (i + 0.5) * dt);
        energy += u * u * dt;
      }
      EXPECT_LE(std::sqrt(energy), a.wind.l2_norm * (1.0 + 1e-6)) << "V " << v << ", H " << h;
      if (v == 9.0) {
        EXPECT_NEAR(std::sqrt(energy), a.wind.l2_norm, 1e-6 * a.wind.l2_norm);
      }
    }
}

// Symmetric flight decouples the lateral states exactly, at every take-off airspeed of the
// campaign's range; the round-off of the finite differences must not couple them. At 10.75 m/s
// it did (entries of 1.2e-8 of their rows survived the former threshold 1e-9): 57 states were
// kept instead of 28, and the reduced model's error rose from 0.4 % to 2.4 %.
TEST(TakeoffAnalysis, NoLateralStateSurvivesAtAnyTakeoffAirspeed) {
  std::size_t kept_at_nominal = 0;
  for (const double v : {10.0, 10.75, 9.0, 11.0}) {
    TakeoffAnalysisSettings s;
    s.order = 12;
    s.wind.campaign_file = campaign_for_scenario(takeoff_file());
    const TakeoffAnalysis a = analyse_takeoff(
        sim::load_scenario(takeoff_file(), {{"scenario.initial.veas_mps", std::to_string(v)}}), s);
    ASSERT_TRUE(a.ok) << a.reason;
    const auto& names = a.loop.models.front().state_names;
    for (const auto& name : names)
      for (const char* lateral : {"y_e_m", "roll_rad", "yaw_rad", "v_b_mps", "p_radps", "r_radps",
                                  "aileron", "rudder", "roll_rate", "yaw_rate"})
        EXPECT_EQ(name.find(lateral), std::string::npos) << name << " at " << v << " m/s";
    if (v == 10.0) kept_at_nominal = names.size();
    EXPECT_EQ(names.size(), kept_at_nominal) << "at " << v << " m/s";
    EXPECT_LT(a.reduction_d.relative_final, 0.01) << "at " << v << " m/s";
  }
}

}  // namespace
}  // namespace hale::linearize
