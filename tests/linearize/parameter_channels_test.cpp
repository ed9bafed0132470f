// The parameter channels of the analysis loop (linearize/analysis_loop.hpp): the LFT of the
// campaign's derivative factors, closed with delta_k in [-1, 1], must be the linearisation of
// another aircraft - the one whose factor is 1 + 0.15 delta_k, linearised on its own (no parameter
// channels) along the same trajectory - to 1e-6 of each matrix's largest entry at every grid time.
// The second linearisation perturbs the increments themselves, the first a load input whose
// gain comes from the trim's derivatives: two routes to the same Jacobian.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "common/error.hpp"
#include "linearize/campaign_ranges.hpp"
#include "linearize/takeoff_analysis.hpp"
#include "linearize_test_support.hpp"
#include "sim/scenario.hpp"
#include "tests/support/scratch.hpp"

namespace hale::linearize {
namespace {

const std::string kScenario = testing::source_path("data/scenarios/takeoff.yaml");
const std::string kCampaign = testing::source_path("data/campaigns/takeoff.yaml");

TakeoffAnalysisSettings coarse() {
  TakeoffAnalysisSettings s;
  s.grid_s = 0.5;  // 21 grid times: every phase of the takeoff, a short test
  return s;
}

double largest_relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

TEST(ParameterChannels, TheCampaignGivesTheRangesOfItsDerivativeFactors) {
  const sim::Scenario sc = sim::load_scenario(kScenario);
  const auto ranges = campaign_parameter_ranges(kCampaign, sc.aircraft->uncertainty);
  ASSERT_EQ(ranges.size(), 2u);  // C_m_alpha and C_m_q, +-15 % (the campaign file)
  EXPECT_EQ(ranges[0].factor, DerivativeFactor::kCmAlpha);
  EXPECT_EQ(ranges[1].factor, DerivativeFactor::kCmQ);
  for (const auto& r : ranges) {
    EXPECT_NEAR(r.low, 0.85, 1e-12);
    EXPECT_NEAR(r.high, 1.15, 1e-12);
  }
}

TEST(ParameterChannels, ClosedLftIsTheLinearisationWithTheFactorAlongTheSameTrajectory) {
  const sim::Scenario sc = sim::load_scenario(kScenario);
  TakeoffAnalysisSettings s = coarse();
  s.parameters = campaign_parameter_ranges(kCampaign, sc.aircraft->uncertainty);
  const TakeoffAnalysis lft = analyse_takeoff(sc, s);
  ASSERT_TRUE(lft.ok) << lft.reason;
  ASSERT_EQ(lft.parameters.size(), 2u);
  const StateSpace& first = lft.loop_full.models.front();
  EXPECT_EQ(first.input_names[1], "w_cm_alpha");
  EXPECT_EQ(first.input_names[2], "w_cm_q");
  EXPECT_EQ(first.output_names[1], "v_cm_alpha");
  EXPECT_EQ(first.output_names[2], "v_cm_q");

  // Each end of each range, a corner of the box, and a point inside it (the LFT is affine in
  // the factors, so any delta must match, not only the ends).
  const std::vector<std::vector<double>> deltas = {{-1, 0}, {1, 0},  {0, -1},
                                                   {0, 1},  {1, -1}, {0.5, 0.25}};
  for (const auto& delta : deltas) {
    const double k_alpha = 1.0 + 0.15 * delta[0], k_q = 1.0 + 0.15 * delta[1];
    const sim::Scenario other = sim::load_scenario(
        kScenario, {{"aircraft.uncertainty.cm_alpha_factor", std::to_string(k_alpha)},
                    {"aircraft.uncertainty.cm_q_factor", std::to_string(k_q)}});
    TakeoffAnalysisSettings os = coarse();
    os.reference_trajectory = true;
    const TakeoffAnalysis direct = analyse_takeoff(other, os);
    ASSERT_TRUE(direct.ok) << direct.reason;
    ASSERT_EQ(direct.grid.size(), lft.grid.size());
    // Two measures: relative to the matrix's largest entry (the requirement's), and relative to
    // the change the factor makes (the modal and actuator entries dwarf the pitch-moment ones,
    // so the first alone would pass for a wrong channel too).
    double worst = 0.0, worst_of_change = 0.0, smallest_change = 1.0;
    for (std::size_t k = 0; k < lft.grid.size(); ++k) {
      const StateSpace closed =
          close_parameter_channels(lft.loop_full.models[k], lft.parameters, delta);
      const StateSpace& want = direct.loop_full.models[k];
      ASSERT_EQ(closed.state_names, want.state_names);
      ASSERT_EQ(closed.input_names, want.input_names);
      ASSERT_EQ(closed.output_names, want.output_names);
      const StateSpace nominal =
          close_parameter_channels(lft.loop_full.models[k], lft.parameters, {0.0, 0.0});
      for (const auto& [got, ref, nom] :
           {std::tuple{&closed.a, &want.a, &nominal.a}, std::tuple{&closed.b, &want.b, &nominal.b},
            std::tuple{&closed.c, &want.c, &nominal.c},
            std::tuple{&closed.d, &want.d, &nominal.d}}) {
        worst = std::max(worst, largest_relative_difference(*got, *ref));
        const double change = (*ref - *nom).cwiseAbs().maxCoeff();
        if (change > 0.0) {
          worst_of_change = std::max(worst_of_change, (*got - *ref).cwiseAbs().maxCoeff() / change);
          smallest_change =
              std::min(smallest_change, change / std::max(ref->cwiseAbs().maxCoeff(), 1e-300));
        }
      }
    }
    EXPECT_LE(worst, 1e-6) << "delta = (" << delta[0] << ", " << delta[1] << ")";
    EXPECT_LE(worst_of_change, 1e-6) << "delta = (" << delta[0] << ", " << delta[1] << ")";
    std::printf(
        "delta = (%g, %g): largest difference %.3g of the largest entry, %.3g of the factor's "
        "change (which is %.3g of the largest entry at least)\n",
        delta[0], delta[1], worst, worst_of_change, smallest_change);
  }
}

TEST(ParameterChannels, AnUnboundedDispersionOrAnUncoveredFactorIsBadInput) {
  const sim::Scenario sc = sim::load_scenario(kScenario);
  const std::string dir = (hale::testing::scratch_root() / "hale_parameter_channels").string();
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& dispersion) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << "name: t\nruns: 2\nmaster_seed: 1\nscenario: " << kScenario
                        << "\ndispersions:\n"
                        << dispersion;
    return path;
  };
  const auto message = [&](const std::string& file) {
    try {
      (void)campaign_parameter_ranges(file, sc.aircraft->uncertainty);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string normal = message(write(
      "normal.yaml",
      "  - {key: aircraft.uncertainty.cm_alpha_factor, distribution: normal, reference: relative, "
      "mean: 0, sigma: 0.05}\n"));
  EXPECT_NE(normal.find("aircraft.uncertainty.cm_alpha_factor"), std::string::npos) << normal;
  EXPECT_NE(normal.find("bounded distribution"), std::string::npos) << normal;
  const std::string stiffness = message(write("stiffness.yaml",
                                              "  - {key: aircraft.uncertainty.stiffness_factor, "
                                              "distribution: uniform, reference: relative, "
                                              "min: -0.1, max: 0.1}\n"));
  EXPECT_NE(stiffness.find("aircraft.uncertainty.stiffness_factor"), std::string::npos)
      << stiffness;
  EXPECT_NE(stiffness.find("parameter channels carry"), std::string::npos) << stiffness;
  // The campaign's own checks hold here too (one reader): a range that excludes the nominal factor
  // (1.05 to 1.15 of 1) is refused, as `hale mc` refuses it, instead of being covered as given.
  const std::string off_nominal = message(write(
      "off_nominal.yaml",
      "  - {key: aircraft.uncertainty.cm_q_factor, distribution: uniform, reference: relative, "
      "min: 0.05, max: 0.15}\n"));
  EXPECT_NE(off_nominal.find("contain the nominal"), std::string::npos) << off_nominal;
  EXPECT_NE(off_nominal.find("dispersions.0"), std::string::npos) << off_nominal;
}

}  // namespace
}  // namespace hale::linearize
