// Robust finite-horizon IQC bound on the 20-state LTV example (data/iqc/example_ltv20.*): one
// bound, a 12-point sweep over b, and single Riccati solves. Counters report Riccati solves per
// bound and the time per solve. Run: <build>/bench/bench_iqc --benchmark_min_time=0
#include <benchmark/benchmark.h>

#include "iqc/analysis.hpp"
#include "iqc/example_system.hpp"
#include "iqc/problem_file.hpp"

namespace {

hale::iqc::AnalysisProblem example_problem() {
  return hale::iqc::load_problem(std::string(HALE_SOURCE_DIR) + "/data/iqc/example_ltv20.yaml")
      .problem;
}

void BM_RobustBound(benchmark::State& state) {
  auto p = example_problem();
  p.settings.optimizer.threads = static_cast<int>(state.range(0));
  hale::iqc::AnalysisResult r;
  for (auto _ : state) r = hale::iqc::analyse(p);
  state.counters["gamma"] = r.gamma;
  state.counters["riccati_solves"] = static_cast<double>(r.riccati_solves);
  state.counters["ms_per_solve"] = 1e3 * r.seconds / static_cast<double>(r.riccati_solves);
  state.counters["evaluations"] = r.optimizer_evaluations;
}
BENCHMARK(BM_RobustBound)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

void BM_SweepBound12(benchmark::State& state) {
  const auto base = example_problem();
  long solves = 0;
  double largest = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 12; ++i) {
      auto p = base;
      p.settings.optimizer.threads = 2;
      const double b = 0.05 * (i + 1);
      p.uncertainty.set_bound(b);
      const auto r = hale::iqc::analyse(p);
      solves += r.riccati_solves;
      if (r.feasible) largest = b;
    }
  }
  state.counters["riccati_solves"] = static_cast<double>(solves);
  state.counters["largest_feasible_b"] = largest;
}
BENCHMARK(BM_SweepBound12)->Iterations(1)->Unit(benchmark::kSecond);

void BM_SingleRiccatiSolve(benchmark::State& state) {
  const auto p = example_problem();
  const auto H = hale::iqc::extended_system(p);
  const std::vector<double> theta(static_cast<std::size_t>(p.uncertainty.num_parameters()), 0.0);
  const Eigen::MatrixXd M = p.uncertainty.matrix(theta);
  hale::iqc::RdeOptions opt;
  opt.ode.linear_solver = state.range(0) == 0   ? hale::iqc::LinearSolverKind::kNewtonLyapunov
                          : state.range(0) == 1 ? hale::iqc::LinearSolverKind::kKrylovLyapunov
                                                : hale::iqc::LinearSolverKind::kDense;
  const hale::iqc::ExtendedSizes sz{p.nw, p.nd(), p.uncertainty.nz(), p.ne()};
  hale::iqc::RdeResult r;
  for (auto _ : state) r = hale::iqc::solve_rde(H, sz, M, 50.0, p.metric, p.horizon, opt);
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(r.stats.rhs_evals);
  state.counters["feasible"] = r.feasible() ? 1 : 0;
}
BENCHMARK(BM_SingleRiccatiSolve)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
