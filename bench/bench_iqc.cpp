// Robust finite-horizon IQC bound on the 20-state LTV example (data/iqc/example_ltv20.*): one
// bound, a 12-point sweep over b, and single Riccati solves with each linear solver. Counters
// report Riccati solves per bound and the time per solve. With HALE_IQC_BENCH_PROBLEM set to a
// problem file (for the takeoff: `hale linearize --scenario data/scenarios/takeoff.yaml --out DIR
// --order 12 --no-parameter-channels`, then DIR/problem.yaml) the same is measured on it, plus a
// 10-point horizon sweep (T - t0 = 1..10 s). BM_TakeoffCoveredBound: the takeoff's covered and
// disk-only bounds at the design b. Run: <build>/bench/bench_iqc --benchmark_min_time=0
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "bench/scratch.hpp"
#include "iqc/analysis.hpp"
#include "iqc/example_system.hpp"
#include "iqc/problem_file.hpp"
#include "linearize/campaign_ranges.hpp"
#include "linearize/takeoff_analysis.hpp"
#include "sim/scenario.hpp"

namespace {

hale::iqc::AnalysisProblem example_problem() {
  return hale::iqc::load_problem(std::string(HALE_SOURCE_DIR) + "/data/iqc/example_ltv20.yaml")
      .problem;
}

bool given_problem(hale::iqc::AnalysisProblem& p, benchmark::State& state) {
  const char* file = std::getenv("HALE_IQC_BENCH_PROBLEM");
  if (file == nullptr) {
    state.SkipWithError("HALE_IQC_BENCH_PROBLEM not set");
    return false;
  }
  p = hale::iqc::load_problem(file).problem;
  return true;
}

void report(benchmark::State& state, const hale::iqc::AnalysisResult& r) {
  state.counters["gamma"] = r.gamma;
  state.counters["riccati_solves"] = static_cast<double>(r.riccati_solves);
  state.counters["optimizer_solves"] = static_cast<double>(r.optimizer_solves);
  state.counters["polish_solves"] = static_cast<double>(r.polish_solves);
  state.counters["ms_per_solve"] = 1e3 * r.seconds / static_cast<double>(r.riccati_solves);
  state.counters["evaluations"] = r.optimizer_evaluations;
}

void report_sweep(benchmark::State& state, const std::vector<hale::iqc::AnalysisResult>& rs) {
  double solves = 0.0;
  int feasible = 0;
  for (const auto& r : rs) {
    solves += static_cast<double>(r.riccati_solves);
    feasible += r.feasible ? 1 : 0;
  }
  state.counters["riccati_solves"] = solves;
  state.counters["feasible_points"] = feasible;
}

void BM_RobustBound(benchmark::State& state) {
  auto p = example_problem();
  p.settings.optimizer.threads = static_cast<int>(state.range(0));
  hale::iqc::AnalysisResult r;
  for (auto _ : state) r = hale::iqc::analyse(p);
  report(state, r);
}
BENCHMARK(BM_RobustBound)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

std::vector<double> bounds12() {
  std::vector<double> b;
  for (int i = 0; i < 12; ++i) b.push_back(0.05 * (i + 1));
  return b;
}

void BM_SweepBound12(benchmark::State& state) {
  auto p = example_problem();
  p.settings.optimizer.threads = 2;
  std::vector<hale::iqc::AnalysisResult> rs;
  for (auto _ : state) rs = hale::iqc::sweep_bound(p, bounds12());
  report_sweep(state, rs);
  double largest = 0.0;
  for (std::size_t i = 0; i < rs.size(); ++i)
    if (rs[i].feasible) largest = bounds12()[i];
  state.counters["largest_feasible_b"] = largest;
}
BENCHMARK(BM_SweepBound12)->Iterations(1)->Unit(benchmark::kSecond);

void BM_ProblemBound(benchmark::State& state) {
  hale::iqc::AnalysisProblem p;
  if (!given_problem(p, state)) return;
  p.settings.optimizer.threads = static_cast<int>(state.range(0));
  hale::iqc::AnalysisResult r;
  for (auto _ : state) r = hale::iqc::analyse(p);
  report(state, r);
}
BENCHMARK(BM_ProblemBound)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

void BM_ProblemSweepBound12(benchmark::State& state) {
  hale::iqc::AnalysisProblem p;
  if (!given_problem(p, state)) return;
  p.settings.optimizer.threads = 2;
  std::vector<hale::iqc::AnalysisResult> rs;
  for (auto _ : state) rs = hale::iqc::sweep_bound(p, bounds12());
  report_sweep(state, rs);
}
BENCHMARK(BM_ProblemSweepBound12)->Iterations(1)->Unit(benchmark::kSecond);

void BM_ProblemSweepHorizon10(benchmark::State& state) {
  hale::iqc::AnalysisProblem p;
  if (!given_problem(p, state)) return;
  p.settings.optimizer.threads = 2;
  std::vector<double> tf;
  for (int i = 1; i <= 10; ++i) tf.push_back(p.horizon.t0_s + i);
  std::vector<hale::iqc::AnalysisResult> rs;
  for (auto _ : state) rs = hale::iqc::sweep_final_time(p, tf);
  report_sweep(state, rs);
}
BENCHMARK(BM_ProblemSweepHorizon10)->Iterations(1)->Unit(benchmark::kSecond);

// Arg: 0 modified Newton with the exact Lyapunov solve (default), 1 GMRES with it as the
// preconditioner, 2 dense direct with a difference-quotient Jacobian.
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

// The takeoff's covered bound at the design b (issue target: within 10 s): the order-12 analysis
// model of the shipped scenario with the shipped campaign's derivative factors as static real
// blocks (as hale study's step 2 writes it), and the same problem with those blocks taken out
// (the disk-only bound). Linearised once, outside the timing.
const hale::iqc::AnalysisProblem& takeoff_covered_problem() {
  static const hale::iqc::AnalysisProblem p = [] {
    const std::string src = HALE_SOURCE_DIR;
    const auto sc = hale::sim::load_scenario(src + "/data/scenarios/takeoff.yaml");
    hale::linearize::TakeoffAnalysisSettings s;
    s.order = 12;
    s.wind.campaign_file = src + "/data/campaigns/takeoff.yaml";
    s.parameters =
        hale::linearize::campaign_parameter_ranges(s.wind.campaign_file, sc.aircraft->uncertainty);
    const auto a = hale::linearize::analyse_takeoff(sc, s);
    const std::string dir = hale::bench::scratch_dir("covered").string();
    hale::linearize::write_takeoff_analysis(a, s, dir);
    return hale::iqc::load_problem(dir + "/problem.yaml").problem;
  }();
  return p;
}

// Arg 0: the covered bound; 1: the disk-only bound of the same problem.
void BM_TakeoffCoveredBound(benchmark::State& state) {
  auto p = takeoff_covered_problem();
  if (state.range(0) == 1) p = hale::iqc::without_blocks(p, hale::iqc::fixed_bound_blocks(p));
  p.settings.optimizer.threads = 2;
  hale::iqc::AnalysisResult r;
  for (auto _ : state) r = hale::iqc::analyse(p);
  report(state, r);
  state.counters["bound_m"] = r.bound;
}
BENCHMARK(BM_TakeoffCoveredBound)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
