// ScenarioCache: a cached variant must fly exactly like the scenario loaded from its files with
// the same overrides (bit-identical histories), and the modes are built once for all variants
// that change only light uncertainty factors or scenario values.
#include "sim/scenario_cache.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "common/error.hpp"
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

double rms(const Eigen::VectorXd& v) {
  return std::sqrt(v.squaredNorm() / static_cast<double>(v.size()));
}

// A light factor (cm_q, the pitch-damping derivative) reaches the cached variant, in the direction
// and with the size the physics gives: the flight changes smoothly with the factor, so the change
// of +15 % is to first order the opposite of the change of -15 % and three times that of +5 %
// (a factor applied the wrong way, twice, or only in one direction fails these); and more pitch
// damping opposes the pitch rate, so the largest nose-up rate of the rotation after release
// drops, and grows with less damping. The stiffness factor needs new modes: a second aircraft load.
TEST(ScenarioCache, UncertaintyChangesTheFlightAndStiffnessReloadsTheModes) {
  ScenarioCache cache(source_path("data/scenarios/takeoff.yaml"));
  const SimulationResult nominal = simulate(cache.load(kShort));
  const SimulationResult more =
      simulate(cache.load(with({{"aircraft.uncertainty.cm_q_factor", "1.15"}})));
  const SimulationResult less =
      simulate(cache.load(with({{"aircraft.uncertainty.cm_q_factor", "0.85"}})));
  const SimulationResult little =
      simulate(cache.load(with({{"aircraft.uncertainty.cm_q_factor", "1.05"}})));
  for (const SimulationResult* r : {&nominal, &more, &less, &little}) {
    ASSERT_EQ(r->status, RunStatus::kOk) << r->reason;
    ASSERT_EQ(r->history.rows(), nominal.history.rows());
  }
  EXPECT_EQ(cache.aircraft_loads(), 1);
  const std::string q = "pitch_rate_dps";
  const Eigen::VectorXd d_more = more.column(q) - nominal.column(q);
  const Eigen::VectorXd d_less = less.column(q) - nominal.column(q);
  const Eigen::VectorXd d_little = little.column(q) - nominal.column(q);
  const double q_nominal = nominal.column(q).maxCoeff(), q_more = more.column(q).maxCoeff(),
               q_less = less.column(q).maxCoeff();
  std::printf(
      "[ measured ] cm_q x1.15: pitch-rate change %.4g dps rms; (d+ + d-)/|d+| %.3f, "
      "(d+ - 3 d+5%%)/|d+| %.3f; peak pitch rate %.4f / %.4f / %.4f dps (x0.85 / 1 / x1.15)\n",
      rms(d_more), rms(d_more + d_less) / rms(d_more), rms(d_more - 3.0 * d_little) / rms(d_more),
      q_less, q_nominal, q_more);
  EXPECT_GT(rms(d_more), 1e-3) << "the factor changes the flight";
  EXPECT_LT(rms(d_more + d_less), 0.25 * rms(d_more))
      << "first order: opposite factors, opposite changes";
  EXPECT_LT(rms(d_more - 3.0 * d_little), 0.12 * rms(d_more))
      << "first order: three times the factor, three times the change";
  EXPECT_LT(q_more, q_nominal) << "more pitch damping, a lower peak pitch rate";
  EXPECT_GT(q_less, q_nominal) << "less pitch damping, a higher peak pitch rate";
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
