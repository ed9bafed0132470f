#pragma once
// The campaign engine: runs the reference (nominal) case, then every run without a record, in
// parallel over OpenMP threads, appending each finished record to the journal in the output
// folder; when all runs have records it writes the sorted records and the statistics
// (montecarlo/summary.hpp). A resumed campaign reads the journal(s) first and runs only what is
// missing, so its final files equal those of an uninterrupted campaign.
//
//   hale::mc::EngineOptions options;
//   options.out_dir = "results/mc";
//   options.threads = 2;
//   const auto outcome = hale::mc::run_campaign(campaign, run_function, options);
//   if (outcome.state == hale::mc::CampaignState::kInterrupted) return 130;
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

#include "montecarlo/campaign.hpp"
#include "montecarlo/journal.hpp"
#include "montecarlo/progress.hpp"
#include "montecarlo/record.hpp"
#include "montecarlo/run_interface.hpp"
#include "montecarlo/summary.hpp"

namespace hale::mc {

struct EngineOptions {
  std::string out_dir = "results/mc";
  int threads = 0;      // OpenMP threads; 0 takes the OpenMP default
  bool resume = false;  // continue the journal(s) in out_dir; without it they must not exist
  Progress::Mode progress = Progress::Mode::kQuiet;
  std::ostream* progress_stream = nullptr;     // std::cerr if null
  const std::atomic<bool>* stop = nullptr;     // e.g. InterruptGuard::flag(): stop handing out runs
  std::string journal_name = "journal.jsonl";  // this process's journal inside out_dir
};

enum class CampaignState { kComplete, kInterrupted, kReferenceFailed };

struct CampaignOutcome {
  CampaignState state = CampaignState::kComplete;
  std::string reason;        // why the reference run failed
  std::int64_t runs = 0;     // runs of the campaign
  std::int64_t resumed = 0;  // records found on disk at the start
  std::int64_t ran = 0;      // runs finished by this call
  double wall_s = 0.0;
  nlohmann::ordered_json summary;  // when complete
};

CampaignOutcome run_campaign(const Campaign& campaign, const RunFunction& run,
                             const EngineOptions& options);

// Runs one case and builds its record; exceptions other than InputError become status `error`.
// Returns false if the run was abandoned on a stop request (nothing to record).
bool execute_run(const Campaign& campaign, const RunFunction& run, const ReferenceRun& reference,
                 std::int64_t index, const std::atomic<bool>* stop, RunRecord& record);

// What CampaignRunner checks of the journals in options.out_dir before anything runs: without
// options.resume none may exist; with it each must carry the campaign's fingerprint, and one
// whose data files differ is refused naming the files that changed. Throws InputError.
void check_journals(const Campaign& campaign, const EngineOptions& options);

// The building blocks of run_campaign, also used by the MPI runner.
class CampaignRunner {
 public:
  // Reads every journal*.jsonl in out_dir (all must carry this campaign's fingerprint: a journal
  // started with other data is refused naming the data files that changed). Without
  // options.resume, an existing journal is an InputError (a finished campaign is never
  // overwritten by accident).
  CampaignRunner(const Campaign& campaign, RunFunction run, EngineOptions options);
  // Opens this process's journal (options.journal_name) for appending; before run().
  void open_journal();

  // Runs the nominal case; false, with reason(), if it cannot serve as the reference.
  bool run_reference();
  [[nodiscard]] const ReferenceRun& reference() const { return reference_; }
  [[nodiscard]] const std::string& reason() const { return reason_; }

  // Indices in [0, runs) without a record, ascending.
  [[nodiscard]] std::vector<std::int64_t> missing() const;
  // Runs `indices` over OpenMP threads; returns how many finished. Stops handing out runs when
  // the stop flag rises; rethrows the first InputError of any run after the others stopped.
  std::int64_t run(const std::vector<std::int64_t>& indices);

  void add_record(RunRecord record);  // a record computed elsewhere (another MPI rank)
  [[nodiscard]] const std::map<std::int64_t, RunRecord>& records() const { return records_; }
  [[nodiscard]] bool complete() const;
  [[nodiscard]] std::int64_t resumed() const { return resumed_; }
  // Sorted records and statistics, written atomically into out_dir. Requires complete().
  CampaignFiles write_results() const;

 private:
  Campaign campaign_;
  RunFunction run_;
  EngineOptions options_;
  std::unique_ptr<JournalWriter> journal_;
  ReferenceRun reference_;
  std::string reason_;
  std::map<std::int64_t, RunRecord> records_;
  std::int64_t resumed_ = 0;
  std::uint64_t own_valid_bytes_ = 0;
  std::mutex mutex_;
};

}  // namespace hale::mc
