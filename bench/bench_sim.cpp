// Simulator speed: one right-hand-side evaluation and 15 s of flight (held controls from trim, and
// the closed-loop takeoff), for both CVODE methods and both restart policies at the FCS samples,
// and for the quasi-steady and the unsteady strip aerodynamics.
// Run: build/bench/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "sim/trim.hpp"

namespace {
std::string path(const char* rel) { return std::string(HALE_SOURCE_DIR) + "/" + rel; }

// range(0): 0 the quasi-steady strips (the shipped aircraft), 1 the unsteady ones.
hale::Overrides aero_overrides(const benchmark::State& state) {
  if (state.range(0) == 0) return {};
  return {{"aircraft.aerodynamics.unsteady", "true"}};
}

void BM_RightHandSide(benchmark::State& state) {
  const auto sc =
      hale::sim::load_scenario(path("data/scenarios/trim-hold.yaml"), aero_overrides(state));
  const hale::sim::Dynamics d(sc.aircraft);
  const auto t = hale::sim::trim(d, {10.0, 100.0, 0.0});
  auto ctx = d.make_context();
  hale::models::GustParams g;
  g.gradient_m = 20.0;
  g.amplitude_mps = 0.3;
  ctx.wind.gust = g;
  hale::sim::start_gust(d, t.state, ctx);  // every strip sees its own wind
  Eigen::VectorXd xdot(d.layout().size());
  for (auto _ : state) {
    d.derivative(0.0, t.state, t.inputs, ctx, xdot);
    benchmark::DoNotOptimize(xdot.data());
  }
  state.counters["strips"] = static_cast<double>(sc.aircraft->strips.size());
  state.counters["modes"] = sc.aircraft->n_modes;
  state.counters["states"] = d.layout().size();
}
BENCHMARK(BM_RightHandSide)->Arg(0)->Arg(1);

void run_scenario(benchmark::State& state, const char* file, hale::Overrides overrides) {
  const auto sc = hale::sim::load_scenario(path(file), overrides);
  hale::sim::SimulationResult r;
  for (auto _ : state) {
    r = hale::sim::simulate(sc, {.record_history = false});
    benchmark::DoNotOptimize(r.end_time_s);
  }
  if (r.status != hale::sim::RunStatus::kOk) state.SkipWithError(r.reason.c_str());
  state.counters["rhs_evals"] = static_cast<double>(r.solver.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(r.solver.steps);
  state.counters["err_test_fails"] = static_cast<double>(r.solver.error_test_failures);
  state.counters["nonlin_iters"] = static_cast<double>(r.solver.nonlinear_iterations);
  state.counters["reinits"] = static_cast<double>(r.solver.reinitialisations);
}

// range(0): 0 Adams, 1 BDF, 2 explicit Runge-Kutta, 3 the scenario file's own solver settings;
// range(1): 1 restart the integrator at every FCS sample, 0 only at events. Tolerances are the
// scenario file's.
hale::Overrides solver_overrides(const benchmark::State& state) {
  if (state.range(0) == 3) return {};
  const char* method[] = {"adams", "bdf", "runge_kutta"};
  return {{"scenario.solver.method", method[state.range(0)]},
          {"scenario.solver.reinitialise_each_sample", state.range(1) != 0 ? "true" : "false"}};
}

void BM_TrimHold15s(benchmark::State& state) {
  run_scenario(state, "data/scenarios/trim-hold.yaml", solver_overrides(state));
}

void BM_Takeoff15s(benchmark::State& state) {
  run_scenario(state, "data/scenarios/takeoff.yaml", solver_overrides(state));
}
// The closed-loop takeoff with the scenario file's solver, per aerodynamic model (aero_overrides).
void BM_TakeoffAero15s(benchmark::State& state) {
  run_scenario(state, "data/scenarios/takeoff.yaml", aero_overrides(state));
}
}  // namespace

BENCHMARK(BM_TakeoffAero15s)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrimHold15s)
    ->ArgsProduct({{0, 1, 2}, {1, 0}})
    ->Args({3, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Takeoff15s)
    ->ArgsProduct({{0, 1, 2}, {1, 0}})
    ->Args({3, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
