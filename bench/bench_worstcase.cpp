// The worst-case search at the design b on the shipped HALE (the target: within 60 s on
// 2 cores, and a value at least the worst of the 1000-run campaign), as `hale study` runs it:
// the IQC bound and its worst-case wind, the linear lower bound over the Delta family, and the
// nonlinear search (wind series, Delta, then the 1-cos family). Also the linear lower bound alone.
// Run: build/bench/bench_worstcase --benchmark_repetitions=3
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>

#include "bench/scratch.hpp"
#include "cli/search_space.hpp"
#include "iqc/problem_file.hpp"
#include "linearize/takeoff_analysis.hpp"
#include "sim/scenario.hpp"
#include "worstcase/sandwich.hpp"

namespace {
std::string path(const char* rel) { return std::string(HALE_SOURCE_DIR) + "/" + rel; }

// The study's analysis problem (order 12, 0.05 s grid, the campaign's gust norm).
const hale::iqc::AnalysisProblem& problem() {
  static const hale::iqc::AnalysisProblem p = [] {
    const auto scenario = hale::sim::load_scenario(path("data/scenarios/takeoff.yaml"));
    hale::linearize::TakeoffAnalysisSettings s;
    s.order = 12;
    s.bound = 0.51;
    s.wind.campaign_file = path("data/campaigns/takeoff.yaml");
    const auto a = hale::linearize::analyse_takeoff(scenario, s);
    const std::string dir = hale::bench::scratch_dir("worstcase").string();
    hale::linearize::write_takeoff_analysis(a, s, dir);
    return hale::iqc::load_problem(dir + "/problem.yaml").problem;
  }();
  return p;
}

void BM_DesignBoundSandwich(benchmark::State& state) {
  const auto& p = problem();
  hale::worstcase::TakeoffSearchSettings s;
  s.scenario_file = path("data/scenarios/takeoff.yaml");
  hale::cli::apply_campaign(path("data/campaigns/takeoff.yaml"), s.scenario_file, false, s);
  for (auto _ : state) {
    const hale::worstcase::Sandwich sw = hale::worstcase::sandwich_at(p, 0.51, s);
    benchmark::DoNotOptimize(sw.nonlinear_lower_m);
    state.counters["upper_m"] = sw.upper_m;
    state.counters["linear_lower_m"] = sw.linear.bound;
    state.counters["nonlinear_lower_m"] = sw.nonlinear_lower_m;
    state.counters["simulations"] = sw.nonlinear ? sw.nonlinear->simulations : 0;
    state.counters["search_s"] = sw.nonlinear ? sw.nonlinear->seconds : 0.0;
    state.counters["iqc_s"] = sw.iqc_seconds;
    state.counters["linear_s"] = sw.linear_seconds;
  }
}
BENCHMARK(BM_DesignBoundSandwich)->Iterations(1)->Unit(benchmark::kSecond);

void BM_LinearLowerBound(benchmark::State& state) {
  const auto& p = problem();
  // const: DoNotOptimize of a mutable double can clobber it under GCC (its "+r" constraint).
  for (auto _ : state) {
    const hale::worstcase::LinearLowerBound lb = hale::worstcase::linear_lower_bound(p, 0.51);
    benchmark::DoNotOptimize(lb.bound);
    state.counters["bound_m"] = lb.bound;
    state.counters["gramian_solves"] = lb.gramian_solves;
  }
}
BENCHMARK(BM_LinearLowerBound)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
