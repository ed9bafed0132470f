// ScenarioCache: a cached variant must fly exactly like the scenario loaded from its files with
// the same overrides (bit-identical histories), and the modes are built once for all variants
// that change only light uncertainty factors or scenario values.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "sim/scenario_cache.hpp"
#include "sim/simulation.hpp"
#include "test_aircraft.hpp"

namespace hale::sim {
namespace {
using testing::source_path;

const Overrides kShort = {{"scenario.timeline.end_s", "7"}};

Overrides with(Overrides extra) {
  Overrides o = kShort;
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

TEST(ScenarioCache, CachedVariantFliesLikeTheScenarioLoadedFromFiles) {
  const std::string file = source_path("data/scenarios/takeoff.yaml");
  ScenarioCache cache(file);
  for (const Overrides& o : {with({}), with({{"aircraft.uncertainty.cm_q_factor", "1.15"},
                                           {"aircraft.uncertainty.cm_alpha_factor", "0.85"},
                                           {"scenario.initial.veas_mps", "10.5"}})}) {
    const SimulationResult cached = simulate(cache.load(o));
    const SimulationResult direct = simulate(load_scenario(file, o));
    ASSERT_EQ(cached.status, RunStatus::kOk) << cached.reason;
    ASSERT_EQ(cached.history.rows(), direct.history.rows());
    EXPECT_TRUE((cached.history.array() == direct.history.array()).all());
  }
  EXPECT_EQ(cache.aircraft_loads(), 1);
}

TEST(ScenarioCache, UncertaintyChangesTheFlightAndStiffnessReloadsTheModes) {
  ScenarioCache cache(source_path("data/scenarios/takeoff.yaml"));
  const SimulationResult nominal = simulate(cache.load(kShort));
  const SimulationResult softer = simulate(cache.load(with({{"aircraft.uncertainty.cm_q_factor", "1.15"}})));
  EXPECT_GT((nominal.history - softer.history).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(cache.aircraft_loads(), 1);
  (void)cache.load(with({{"aircraft.uncertainty.stiffness_factor", "1.1"}}));
  EXPECT_EQ(cache.aircraft_loads(), 2);
}

TEST(ScenarioCache, BadFactorIsAnInputError) {
  ScenarioCache cache(source_path("data/scenarios/takeoff.yaml"));
  EXPECT_THROW((void)cache.load({{"aircraft.uncertainty.cm_q_factor", "-1"}}), InputError);
  EXPECT_THROW((void)cache.load({{"aircraft.uncertainty.cm_q_factr", "1"}}), InputError);
}

}  // namespace
}  // namespace hale::sim
