// The unsteady strips' lags in mirror coordinates against independent truths: a state
// transformation leaves every frequency response of the plant unchanged, and in symmetric flight
// the longitudinal channels need no lateral state, no antisymmetric mode and no antisymmetric lag
// (the classical decoupling of symmetric flight), which in strip coordinates the pruning could
// not see.
#include "linearize/mirror_lags.hpp"

#include <gtest/gtest.h>

#include "fcs/continuous_law.hpp"
#include "linearize/analysis_loop.hpp"
#include "linearize/structural_pruning.hpp"
#include "linearize_test_support.hpp"

namespace hale::linearize {
namespace {

TEST(MirrorLags, EveryResponseIsUnchangedAndTheLongitudinalLoopNeedsNoAntisymmetricState) {
  const auto aircraft = testing::shipped_unsteady_aircraft();
  const sim::Dynamics d(aircraft);
  PlantLinearization strip = linearize_plant(d, testing::trim_point(d));
  const MirrorLags lags = mirror_lags(*aircraft, d.layout());
  // Every strip of the wing and the horizontal tail has its mirror image; each pair has the
  // five lags of the Wagner and Kuessner fits.
  int paired_strips = 0;
  for (const auto& s : aircraft->surfaces)
    if (!s.vertical) paired_strips += s.strip_count;
  EXPECT_EQ(lags.pairs.size(), static_cast<std::size_t>(paired_strips / 2 * 5));
  PlantLinearization mirror = strip;
  to_mirror_coordinates(mirror, lags);
  for (double w : {0.05, 0.5, 3.0, 20.0, 150.0}) {
    const Eigen::MatrixXcd gs = strip.model.response({0.0, w});
    const Eigen::MatrixXcd gm = mirror.model.response({0.0, w});
    EXPECT_LT((gs - gm).norm(), 1e-9 * gs.norm()) << "at " << w << " rad/s";
  }

  remove_round_off(mirror);
  const StateSpace g = analysis_loop(
      mirror.model, fcs::continuous_law(testing::shipped_laws(), fcs::Mode::kFlightPath, false),
      d.aircraft().sensors, LoopOptions{});
  const StateSpace kept = g.keep_states(structurally_needed_states({&g}));
  const auto& labels = aircraft->structure.labels();
  int symmetric_lags = 0;
  for (const auto& name : kept.state_names) {
    for (const char* lateral : {"y_e_m", "roll_rad", "yaw_rad", "v_b_mps", "p_radps", "r_radps",
                                "aileron", "rudder", "anti_strip"})
      EXPECT_EQ(name.find(lateral), std::string::npos) << name;
    if (name.rfind("plant.eta", 0) == 0) {
      const auto k = static_cast<std::size_t>(std::stoi(name.substr(9)));
      EXPECT_EQ(labels[k - 1].rfind("antisym", 0), std::string::npos) << name;
    }
    if (name.find("sym_strip") != std::string::npos) ++symmetric_lags;
  }
  EXPECT_EQ(symmetric_lags, static_cast<int>(lags.pairs.size())) << "every symmetric lag matters";
}

}  // namespace
}  // namespace hale::linearize
