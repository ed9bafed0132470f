// hale-mpi: `hale mc` split across MPI ranks (nodes), with the same options and the same files:
//
//   mpirun -np 4 hale-mpi --campaign data/campaigns/takeoff.yaml --threads 2 --out results/mc
//
// Rank r runs the indices i with i mod size == r over its own OpenMP threads; rank 0 gathers the
// records over MPI and writes the results (montecarlo/mpi_campaign.hpp). Only rank 0 prints.
#include <mpi.h>

#include <exception>
#include <iostream>
#include <sstream>

#include "cli/options.hpp"
#include "cli/takeoff_binding.hpp"
#include "common/error.hpp"
#include "montecarlo/campaign.hpp"
#include "montecarlo/command.hpp"
#include "montecarlo/engine.hpp"
#include "montecarlo/mpi_campaign.hpp"

namespace {

constexpr const char* kUsage = "--campaign FILE [options]  (as: mpirun -np N hale-mpi OPTIONS)";

// Parses the options; false after --help.
bool parse(int argc, char** argv, hale::mc::CampaignOptions& options, std::ostream& help) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  hale::mc::add_campaign_options(desc, options);
  po::variables_map vm;
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::streambuf* const saved = std::cout.rdbuf(help.rdbuf());  // usage on rank 0 only
  const bool go = hale::cli::parse_options("mc", kUsage, desc, args, vm);
  std::cout.rdbuf(saved);
  return go;
}

// The input as every rank reads it (options, campaign file, data): 0, or 2 with the message (3 for
// an internal error).
// Done before any collective call, so that all ranks agree on bad input and end together with
// one message instead of racing each other's MPI_Abort.
int check_input(int argc, char** argv, std::string& message) {
  try {
    std::ostringstream ignored;
    hale::mc::CampaignOptions options;
    if (!parse(argc, argv, options, ignored)) return 0;
    // The campaign as run_campaign_command prepares it, with the same data files and so the same
    // fingerprint as `hale mc`; then the journals in --out, so that a resume with changed data
    // (or a journal without --resume) ends every rank with exit 2 before any collective call.
    const bool runs = !options.dry_run && !options.only;
    hale::mc::CampaignBinding binding;
    const hale::mc::Campaign campaign =
        hale::mc::prepare_campaign(options, hale::cli::bind_takeoff, binding, runs);
    if (runs) {
      hale::mc::EngineOptions engine;
      engine.out_dir = options.out_dir;
      engine.resume = options.resume;
      hale::mc::check_journals(campaign, engine);
    }
    return 0;
  } catch (const hale::InputError& e) {
    message = e.what();
    return 2;
  } catch (const std::exception& e) {
    message = std::string("internal error: ") + e.what();
    return 3;
  }
}

int run(int argc, char** argv, bool primary) {
  std::ostringstream silent;
  hale::mc::CampaignOptions options;
  if (!parse(argc, argv, options, primary ? std::cout : silent)) return 0;
  hale::mc::CampaignExecution execution;
  execution.primary = primary;
  execution.run = [](const hale::mc::Campaign& campaign, const hale::mc::RunFunction& f,
                     const hale::mc::EngineOptions& engine) {
    return hale::mc::run_campaign_mpi(campaign, f, engine, MPI_COMM_WORLD);
  };
  return hale::mc::run_campaign_command(options, hale::cli::bind_takeoff,
                                        primary ? std::cout : silent, execution);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  // Bad input: every rank checks, the lowest rank that found it prints, all exit with 2.
  std::string message;
  const int mine = check_input(argc, argv, message);
  int worst = 0;
  MPI_Allreduce(&mine, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (worst != 0) {
    int reporter = mine != 0 ? rank : size;
    MPI_Allreduce(MPI_IN_PLACE, &reporter, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (rank == reporter) std::cerr << "hale-mpi: error: " << message << std::endl;
    MPI_Finalize();
    return worst;
  }

  // Past the input check an error on one rank ends the whole job: the others may be waiting in
  // a collective call.
  int code = 0;
  try {
    code = run(argc, argv, rank == 0);
  } catch (const hale::InputError& e) {
    std::cerr << "hale-mpi (rank " << rank << "): error: " << e.what() << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 2);
  } catch (const std::exception& e) {
    std::cerr << "hale-mpi (rank " << rank << "): internal error: " << e.what() << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  MPI_Finalize();
  return code;
}
