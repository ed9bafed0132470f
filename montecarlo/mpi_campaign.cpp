#include "montecarlo/mpi_campaign.hpp"

#include <chrono>
#include <sstream>

#include "common/error.hpp"
#include "common/timing.hpp"

namespace hale::mc {
namespace {

int rank_of(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int size_of(MPI_Comm comm) {
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

// Concatenated JSON lines of all records of every rank, on rank 0.
std::string gather_lines(const std::string& mine, MPI_Comm comm) {
  const int size = size_of(comm);
  const int root = 0;
  HALE_DEMAND(mine.size() < static_cast<std::size_t>(INT32_MAX),
              "records too large for one gather");
  int length = static_cast<int>(mine.size());
  std::vector<int> lengths(static_cast<std::size_t>(size));
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, root, comm);
  std::vector<int> offsets(static_cast<std::size_t>(size), 0);
  std::size_t total = 0;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    offsets[i] = static_cast<int>(total);
    total += static_cast<std::size_t>(lengths[i]);
  }
  std::string all(rank_of(comm) == root ? total : 0, '\0');
  MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
              root, comm);
  return all;
}

}  // namespace

CampaignOutcome run_campaign_mpi(const Campaign& campaign, const RunFunction& run,
                                 EngineOptions options, MPI_Comm comm) {
  const auto start = std::chrono::steady_clock::now();
  const int rank = rank_of(comm);
  const int size = size_of(comm);
  options.journal_name = "journal.rank" + std::to_string(rank) + ".jsonl";
  if (rank != 0) options.progress = Progress::Mode::kQuiet;

  // Every rank reads the journals before any rank creates its own, so that a fresh campaign does
  // not mistake a sibling's new journal for an earlier campaign's.
  CampaignRunner runner(campaign, run, options);
  MPI_Barrier(comm);
  runner.open_journal();

  CampaignOutcome outcome;
  outcome.runs = campaign.runs;
  outcome.resumed = runner.resumed();
  int reference_ok = runner.run_reference() ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &reference_ok, 1, MPI_INT, MPI_MIN, comm);
  if (reference_ok == 0) {
    outcome.state = CampaignState::kReferenceFailed;
    outcome.reason =
        runner.reason().empty() ? "reference run failed on another rank" : runner.reason();
    return outcome;
  }

  std::vector<std::int64_t> share;
  for (const std::int64_t i : runner.missing())
    if (i % size == rank) share.push_back(i);
  auto ran = static_cast<long long>(runner.run(share));
  MPI_Allreduce(MPI_IN_PLACE, &ran, 1, MPI_LONG_LONG, MPI_SUM, comm);
  outcome.ran = ran;

  std::string mine;
  for (const auto& kv : runner.records()) mine += to_json_line(campaign, kv.second);
  const std::string all = gather_lines(mine, comm);
  int complete = 0;
  if (rank == 0) {
    std::istringstream lines(all);
    std::string line;
    while (std::getline(lines, line))
      runner.add_record(record_from_json(campaign, nlohmann::json::parse(line)));
    complete = runner.complete() ? 1 : 0;
    if (complete) outcome.summary = runner.write_results().summary;
  }
  MPI_Bcast(&complete, 1, MPI_INT, 0, comm);
  outcome.state = complete ? CampaignState::kComplete : CampaignState::kInterrupted;
  outcome.wall_s = seconds_since(start);
  return outcome;
}

}  // namespace hale::mc
