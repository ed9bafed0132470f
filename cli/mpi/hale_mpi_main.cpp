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
#include "montecarlo/command.hpp"
#include "montecarlo/mpi_campaign.hpp"

namespace {

int run(int argc, char** argv, bool primary) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  hale::mc::CampaignOptions options;
  hale::mc::add_campaign_options(desc, options);
  po::variables_map vm;
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::ostringstream silent;
  if (!hale::cli::parse_options("mc", "--campaign FILE [options]  (as: mpirun -np N hale-mpi OPTIONS)",
                                desc, args, vm))
    return 0;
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
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int code = 0;
  // Bad input is found by every rank alike; any error ends the whole job, since the other ranks
  // may be waiting in a collective call.
  try {
    code = run(argc, argv, rank == 0);
  } catch (const hale::InputError& e) {
    if (rank == 0) std::cerr << "hale-mpi: error: " << e.what() << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 2);
  } catch (const std::exception& e) {
    std::cerr << "hale-mpi (rank " << rank << "): internal error: " << e.what() << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  MPI_Finalize();
  return code;
}
