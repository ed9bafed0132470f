#include "montecarlo/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>

#include "common/error.hpp"
#include "common/threads.hpp"
#include "common/timing.hpp"
#include "montecarlo/sampling.hpp"

namespace hale::mc {
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> journals_in(const std::string& dir) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.rfind("journal", 0) == 0 &&
        entry.path().extension() == ".jsonl")
      out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A journal of another campaign, or of this one with other data: never continued. The message
// names every data file that changed, so the user knows what to restore.
[[noreturn]] void refuse_journal(const fs::path& journal, const JournalContents& contents,
                                 const Campaign& campaign, const std::string& print) {
  const std::string path = journal.string();
  if (!contents.data_files.is_null()) {
    const std::vector<std::string> changes =
        data_file_changes(data_files_from_json(contents.data_files, path), campaign.data_files,
                          campaign_folder(campaign), "the journal");
    if (!changes.empty()) {
      std::string text;
      for (const auto& c : changes) text += (text.empty() ? "" : "; ") + c;
      throw InputError(path + ": " + text +
                       ": resuming would mix runs of two models (restore the data, or use another "
                       "--out)");
    }
  } else if (!campaign.data_files.empty()) {
    throw InputError(path, "fingerprint", contents.fingerprint,
                     "the fingerprint " + print + " of " + campaign.file +
                         " (the journal lists no data files: it was started by an earlier version, "
                         "so its runs may be of other data; use another --out)");
  }
  throw InputError(path, "fingerprint", contents.fingerprint,
                   "the fingerprint " + print + " of " + campaign.file +
                       " (seed, overrides, dispersions or channel changed; use another --out)");
}

// The records of every journal*.jsonl in options.out_dir (see CampaignRunner); the valid length
// of this process's own journal in `own_valid_bytes`.
std::map<std::int64_t, RunRecord> read_journals(const Campaign& campaign,
                                                const EngineOptions& options,
                                                std::uint64_t* own_valid_bytes) {
  std::map<std::int64_t, RunRecord> records;
  std::error_code ec;
  if (!fs::is_directory(options.out_dir, ec)) return records;
  const std::string print = fingerprint(campaign);
  const fs::path own = fs::path(options.out_dir) / options.journal_name;
  for (const auto& path : journals_in(options.out_dir)) {
    if (!options.resume)
      throw InputError(path.string() +
                       ": a journal of an earlier campaign exists; pass --resume "
                       "to continue it, or choose another --out");
    const JournalContents contents = read_journal(path.string());
    if (path == own && own_valid_bytes != nullptr) *own_valid_bytes = contents.valid_bytes;
    if (contents.valid_bytes == 0) continue;  // only a torn header: nothing was recorded
    if (contents.fingerprint != print) refuse_journal(path, contents, campaign, print);
    for (const auto& j : contents.records) {
      RunRecord r;
      try {
        r = record_from_json(campaign, j);
      } catch (const nlohmann::json::exception& e) {
        throw InputError(path.string() + ": malformed record: " + e.what());
      }
      if (r.index < 0 || r.index >= campaign.runs) continue;  // beyond a reduced --runs
      records.emplace(r.index, std::move(r));
    }
  }
  return records;
}

}  // namespace

void check_journals(const Campaign& campaign, const EngineOptions& options) {
  (void)read_journals(campaign, options, nullptr);
}

bool execute_run(const Campaign& campaign, const RunFunction& run, const ReferenceRun& reference,
                 std::int64_t index, const std::atomic<bool>* stop, RunRecord& record) {
  std::vector<double> samples = sample_values(campaign, index);
  RunCase c = make_case(campaign, index, samples);
  c.stop = stop;
  RunResult result;
  try {
    result = run(c);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    result = RunResult{};
    result.status = RunStatus::kError;
    result.reason = e.what();
  } catch (...) {
    result = RunResult{};
    result.status = RunStatus::kError;
    result.reason = "unknown exception";
  }
  if (result.status == RunStatus::kInterrupted) return false;
  record = make_record(campaign, index, std::move(samples), result, reference);
  return true;
}

CampaignRunner::CampaignRunner(const Campaign& campaign, RunFunction run, EngineOptions options)
    : campaign_(campaign), run_(std::move(run)), options_(std::move(options)) {
  std::error_code ec;
  fs::create_directories(options_.out_dir, ec);
  if (ec || !fs::is_directory(options_.out_dir))
    throw InputError("--out", "", options_.out_dir, "a folder that can be created and written");
  records_ = read_journals(campaign_, options_, &own_valid_bytes_);
  resumed_ = static_cast<std::int64_t>(records_.size());
}

void CampaignRunner::open_journal() {
  const fs::path own = fs::path(options_.out_dir) / options_.journal_name;
  journal_ = std::make_unique<JournalWriter>(own.string(), fingerprint(campaign_), own_valid_bytes_,
                                             data_files_json(campaign_.data_files));
}

bool CampaignRunner::run_reference() {
  RunCase c = reference_case(campaign_);
  c.stop = options_.stop;
  RunResult result;
  try {
    result = run_(c);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    reason_ = std::string("reference run threw: ") + e.what();
    return false;
  }
  return make_reference(campaign_, result, reference_, reason_);
}

std::vector<std::int64_t> CampaignRunner::missing() const {
  std::vector<std::int64_t> out;
  for (std::int64_t i = 0; i < campaign_.runs; ++i)
    if (records_.find(i) == records_.end()) out.push_back(i);
  return out;
}

std::int64_t CampaignRunner::run(const std::vector<std::int64_t>& indices) {
  HALE_DEMAND(journal_ != nullptr, "open_journal() before run()");
  const auto start = std::chrono::steady_clock::now();
  std::ostream& stream = options_.progress_stream ? *options_.progress_stream : std::cerr;
  Progress progress(stream, options_.progress, static_cast<std::int64_t>(indices.size()),
                    campaign_.runs - static_cast<std::int64_t>(indices.size()));
  std::atomic<bool> abort{false};
  std::exception_ptr fatal;
  std::int64_t done = 0;
  const auto n = static_cast<std::int64_t>(indices.size());
  const int threads =
      bounded_threads(options_.threads, omp_get_max_threads(), static_cast<long>(n));

  // Dynamic schedule: run times differ (a diverging run ends early). Each record is independent
  // of the thread that computes it; the files are ordered by index at the end.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t k = 0; k < n; ++k) {
    if (abort.load() || (options_.stop != nullptr && options_.stop->load())) continue;
    try {
      RunRecord record;
      if (!execute_run(campaign_, run_, reference_, indices[static_cast<std::size_t>(k)],
                       options_.stop, record))
        continue;
      journal_->append(to_json_line(campaign_, record));
      const std::lock_guard<std::mutex> lock(mutex_);
      records_.insert_or_assign(record.index, std::move(record));
      ++done;
      progress.update(done, seconds_since(start));
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!fatal) fatal = std::current_exception();
      abort.store(true);
    }
  }
  if (fatal) std::rethrow_exception(fatal);
  journal_->flush();  // every record of this call is on disk before it counts as done
  progress.finish(done, seconds_since(start));
  return done;
}

void CampaignRunner::add_record(RunRecord record) {
  const std::lock_guard<std::mutex> lock(mutex_);
  records_.emplace(record.index, std::move(record));
}

bool CampaignRunner::complete() const {
  return static_cast<std::int64_t>(records_.size()) == campaign_.runs;
}

CampaignFiles CampaignRunner::write_results() const {
  HALE_DEMAND(complete(), "results written before every run has a record");
  std::vector<RunRecord> sorted;
  sorted.reserve(records_.size());
  for (const auto& kv : records_) sorted.push_back(kv.second);
  CampaignFiles files = summarize(campaign_, reference_, sorted);
  write_campaign_files(options_.out_dir, files);
  return files;
}

CampaignOutcome run_campaign(const Campaign& campaign, const RunFunction& run,
                             const EngineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CampaignRunner runner(campaign, run, options);
  runner.open_journal();
  CampaignOutcome outcome;
  outcome.runs = campaign.runs;
  outcome.resumed = runner.resumed();
  if (!runner.run_reference()) {
    outcome.state = CampaignState::kReferenceFailed;
    outcome.reason = runner.reason();
    outcome.wall_s = seconds_since(start);
    return outcome;
  }
  outcome.ran = runner.run(runner.missing());
  outcome.wall_s = seconds_since(start);
  if (!runner.complete()) {
    outcome.state = CampaignState::kInterrupted;
    return outcome;
  }
  outcome.summary = runner.write_results().summary;
  outcome.wall_s = seconds_since(start);
  return outcome;
}

}  // namespace hale::mc
