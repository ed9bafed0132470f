// Engine overhead per run: a campaign of the shipped takeoff dispersions with a trivial run
// function (a fixed 301-sample altitude history), so what is timed is sampling, the record, the
// journal write with fdatasync, and the final statistics and files. The real 1000-run takeoff
// figure comes with the simulator binding.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "bench/scratch.hpp"
#include "common/error.hpp"
#include "montecarlo/campaign.hpp"
#include "montecarlo/engine.hpp"

namespace {

double nominal(const std::string& path) {
  static const std::map<std::string, double> data = {
      {"scenario.initial.veas_mps", 10.0},
      {"aircraft.uncertainty.cm_alpha_factor", 1.0},
      {"aircraft.uncertainty.cm_q_factor", 1.0},
      {"scenario.wind.gust.gradient_m", 20.0},
  };
  const auto it = data.find(path);
  if (it == data.end()) throw hale::InputError("bench data", path, "", "an existing data path");
  return it->second;
}

hale::mc::RunResult trivial_run(const hale::mc::RunCase& c) {
  hale::mc::RunResult r;
  const std::size_t n = 301;  // 15 s at 0.05 s
  r.time_s.resize(n);
  std::vector<double> h(n);
  const double offset = 1e-3 * static_cast<double>(c.index);
  for (std::size_t i = 0; i < n; ++i) {
    r.time_s[i] = 0.05 * static_cast<double>(i);
    h[i] = 0.7 * r.time_s[i] + offset;
  }
  r.channels["altitude_m"] = std::move(h);
  r.metrics["min_altitude_after_release_m"] = 0.0;
  return r;
}

void BM_EngineOverheadPerRun(benchmark::State& state) {
  hale::mc::Campaign campaign = hale::mc::load_campaign(
      std::string(HALE_SOURCE_DIR) + "/data/campaigns/takeoff.yaml", nominal);
  campaign.runs = state.range(0);
  const auto dir = hale::bench::scratch_dir("montecarlo");
  hale::mc::EngineOptions options;
  options.out_dir = dir.string();
  options.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
    const auto outcome = hale::mc::run_campaign(campaign, trivial_run, options);
    benchmark::DoNotOptimize(outcome.ran);
  }
  std::filesystem::remove_all(dir);
  state.counters["per_run_s"] = benchmark::Counter(
      static_cast<double>(campaign.runs),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EngineOverheadPerRun)
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
