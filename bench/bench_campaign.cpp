// The 1000-run takeoff campaign of the reference paper (data/campaigns/takeoff.yaml) with the real
// closed-loop simulator binding, as `hale mc` runs it, on 1 and 2 threads: wall time, runs per
// second, and the peak resident memory of the process. One iteration is a whole campaign (about
// 25-50 s here), so run it with --benchmark_repetitions=3 and quote the medians; the 2-thread
// speed-up is the ratio of the two medians.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <sys/resource.h>

#include "bench/scratch.hpp"
#include "cli/takeoff_binding.hpp"
#include "montecarlo/campaign.hpp"
#include "montecarlo/command.hpp"
#include "montecarlo/engine.hpp"

namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void BM_TakeoffCampaign(benchmark::State& state) {
  const std::string file = std::string(HALE_SOURCE_DIR) + "/data/campaigns/takeoff.yaml";
  const hale::mc::CampaignBinding binding =
      hale::cli::bind_takeoff(hale::mc::scenario_file_of(file));
  hale::mc::Campaign campaign = hale::mc::load_campaign(file, binding.nominal);
  hale::mc::record_data_files(campaign, binding);  // the fingerprint of `hale mc`
  campaign.runs = state.range(0);
  const auto dir = hale::bench::scratch_dir("campaign");
  hale::mc::EngineOptions options;
  options.out_dir = dir.string();
  options.threads = static_cast<int>(state.range(1));
  std::int64_t failed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
    const auto outcome = hale::mc::run_campaign(campaign, binding.run, options);
    if (outcome.state != hale::mc::CampaignState::kComplete) {
      state.SkipWithError(("campaign not complete: " + outcome.reason).c_str());
      break;
    }
    failed = campaign.runs - outcome.summary["ok"].get<std::int64_t>();
  }
  std::filesystem::remove_all(dir);
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(campaign.runs),
                                                    benchmark::Counter::kIsIterationInvariantRate);
  state.counters["failed_runs"] = static_cast<double>(failed);
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_TakeoffCampaign)
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
