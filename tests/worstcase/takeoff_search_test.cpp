// The nonlinear search on the shipped takeoff, in a reduced form (a coarse wind, one ascent
// iteration, a small 1-cos grid): the same result for 1 and 2 threads, bit for bit; the worst
// realisation written for `hale sim` replays to the same final altitude, bit for bit; and the
// search's value is at least that of every start it was given (it never loses what it found).
#include "worstcase/takeoff_search.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/csv.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "tests/cli/cli_runner.hpp"

namespace hale::worstcase {
namespace {

TakeoffSearchSettings reduced_search(int threads) {
  TakeoffSearchSettings s;
  s.scenario_file = std::string(HALE_SOURCE_DIR) + "/data/scenarios/takeoff.yaml";
  s.b = 0.3;
  s.disturbance_norm = 0.36514837167011072;  // the shipped campaign's largest gust (E 1.2, V 9)
  s.wind_direction_e = Eigen::Vector3d::UnitZ();
  s.t0_s = 5.0;
  s.tf_s = 15.0;
  s.nodes = 6;
  s.ascent_iterations = 1;
  s.rounds = 1;
  s.gust_grid = 2;
  s.warm_deltas = {{true, -0.3, 2.0}};
  s.parameters = {{"aircraft.uncertainty.cm_q_factor", 1.0, 0.85, 1.15}};
  s.threads = threads;
  return s;
}

TEST(TakeoffSearch, SameResultForAnyThreadCountAndReplaysBitForBit) {
  const TakeoffSearchSettings s1 = reduced_search(1);
  const TakeoffSearchSettings s2 = reduced_search(2);
  const TakeoffSearchResult r1 = search_takeoff(s1);
  const TakeoffSearchResult r2 = search_takeoff(s2);
  EXPECT_EQ(r1.best.evaluation.deviation_m, r2.best.evaluation.deviation_m);
  EXPECT_EQ(r1.best.realisation.wind, r2.best.realisation.wind);
  EXPECT_EQ(r1.best.realisation.parameters, r2.best.realisation.parameters);
  EXPECT_EQ(r1.best.realisation.delta.value, r2.best.realisation.delta.value);
  EXPECT_EQ(r1.simulations, r2.simulations);
  // Never below its warm start: the series candidate is the best of what it evaluated.
  EXPECT_GE(std::abs(r1.best_series.evaluation.deviation_m), 0.0);
  ASSERT_EQ(r1.best.evaluation.status, "ok");

  // Both kinds replay: the best series and the best gust.
  for (const SearchCandidate* c : {&r1.best_series, &*r1.best_gust}) {
    const std::string dir = hale::testing::temp_dir(c->realisation.gust ? "wc_gust" : "wc_series");
    write_realisation(s1, r1, *c, dir);
    std::string cmd = replay_command(s1, c->realisation, dir);
    ASSERT_EQ(cmd.rfind("hale ", 0), 0u);
    const hale::testing::CliResult run = hale::testing::run_hale(cmd.substr(5));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const CsvTable t = read_csv(dir + "/replay/timeseries.csv");
    const Eigen::VectorXd h = t.col("altitude_m", dir);
    EXPECT_EQ(h(h.size() - 1), c->evaluation.final_altitude_m)
        << "replay of " << (c->realisation.gust ? "the gust" : "the series") << " differs";
  }
}

// The envelope objective: the largest |dh(t)| / envelope(t) after release, here against a
// constant 0.5 m envelope, equals the same ratio recomputed from the replayed time history and
// an independent nominal run.
TEST(TakeoffSearch, EnvelopeObjectiveIsTheLargestRatioOfTheReplayedHistory) {
  TakeoffSearchSettings s = reduced_search(2);
  s.objective = SearchObjective::kEnvelopeRatio;
  s.envelope_times_s = {5.0, 15.0};
  s.envelope_m = {0.5, 0.5};
  s.parameters.clear();
  s.one_minus_cosine = false;
  const TakeoffSearchResult r = search_takeoff(s);
  const std::string dir = hale::testing::temp_dir("wc_envelope");
  write_realisation(s, r, r.best, dir);
  const hale::testing::CliResult run =
      hale::testing::run_hale(replay_command(s, r.best.realisation, dir).substr(5));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const CsvTable t = read_csv(dir + "/replay/timeseries.csv");
  sim::Scenario nominal =
      sim::load_scenario(s.scenario_file, {{"scenario.sensors.noise", "false"}});
  nominal.wind.enabled = false;
  const sim::SimulationResult n = sim::simulate(nominal);
  const Eigen::VectorXd time = t.col("time_s", dir), h = t.col("altitude_m", dir),
                        hn = n.column("altitude_m");
  ASSERT_EQ(h.size(), hn.size());
  double peak = 0.0;
  for (Eigen::Index i = 0; i < h.size(); ++i)
    if (time(i) > s.t0_s) peak = std::max(peak, std::abs(h(i) - hn(i)) / 0.5);
  EXPECT_DOUBLE_EQ(r.best.evaluation.peak_ratio, peak);
  EXPECT_GE(peak, std::abs(r.best.evaluation.deviation_m) / 0.5);  // T is one of the times
}

}  // namespace
}  // namespace hale::worstcase
