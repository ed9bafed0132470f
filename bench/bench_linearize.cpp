// Linearisation speed: the plant Jacobians of the 10 s takeoff (release to end) on a 0.05 s grid
// (201 points; the target is <= 5 s), one point alone, and the whole `hale linearize`
// analysis (nominal run, Jacobians, interconnection, state removal, Gramian value, and with a
// reduction the lag shapes and the reduction error's Gramians), quasi-steady and unsteady.
// Run: build/bench/bench_linearize --benchmark_repetitions=3
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <omp.h>

#include "linearize/takeoff_analysis.hpp"
#include "linearize/trajectory.hpp"
#include "sim/scenario.hpp"

namespace {
std::string path(const char* rel) { return std::string(HALE_SOURCE_DIR) + "/" + rel; }

struct Nominal {
  hale::sim::Scenario scenario;
  hale::linearize::NominalRun run;
};

const Nominal& nominal() {
  static const Nominal n = [] {
    Nominal r;
    r.scenario = hale::sim::load_scenario(path("data/scenarios/takeoff.yaml"));
    r.run = hale::linearize::fly_nominal(r.scenario);
    return r;
  }();
  return n;
}

// range(0): OpenMP threads.
void BM_TakeoffJacobians10s(benchmark::State& state) {
  const Nominal& n = nominal();
  if (!n.run.ok) {
    state.SkipWithError(n.run.reason.c_str());
    return;
  }
  const hale::sim::Dynamics d(n.scenario.aircraft);
  const hale::linearize::NominalTrajectory traj(d, n.run.result);
  const auto grid = hale::linearize::uniform_grid(n.scenario.release_s, n.scenario.end_s, 0.05);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const auto plant = hale::linearize::linearize_along(d, traj, grid);
    benchmark::DoNotOptimize(plant.points.back().model.a.data());
  }
  omp_set_num_threads(saved);
  state.counters["grid_points"] = static_cast<double>(grid.size());
  state.counters["states"] = d.layout().size();
}
BENCHMARK(BM_TakeoffJacobians10s)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_OnePointJacobian(benchmark::State& state) {
  const Nominal& n = nominal();
  const hale::sim::Dynamics d(n.scenario.aircraft);
  const hale::linearize::NominalTrajectory traj(d, n.run.result);
  const auto op = traj.at(10.0);
  for (auto _ : state) {
    const auto lin = hale::linearize::linearize_plant(d, op);
    benchmark::DoNotOptimize(lin.model.a.data());
  }
  state.counters["rhs_evals"] =
      2.0 * (d.layout().size() + hale::linearize::plant_input::kCount) + 1.0;
}
BENCHMARK(BM_OnePointJacobian)->Unit(benchmark::kMicrosecond);

// range(0): the order (0: no reduction); range(1): 1 for the unsteady strips (129 states, the
// lag shapes and the reduction error's Gramians of the 141-state error system; the issue's
// target is <= 5 s).
void BM_WholeTakeoffAnalysis(benchmark::State& state) {
  hale::Overrides overrides;
  if (state.range(1) == 1) overrides = {{"aircraft.aerodynamics.unsteady", "true"}};
  const auto sc = hale::sim::load_scenario(path("data/scenarios/takeoff.yaml"), overrides);
  hale::linearize::TakeoffAnalysisSettings s;
  s.order = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const auto a = hale::linearize::analyse_takeoff(sc, s);
    if (!a.ok) state.SkipWithError(a.reason.c_str());
    benchmark::DoNotOptimize(a.nominal_gain.gain);
  }
}
BENCHMARK(BM_WholeTakeoffAnalysis)
    ->Args({0, 0})
    ->Args({16, 0})
    ->Args({12, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
