// hale mc: a Monte-Carlo campaign of closed-loop simulations. The engine (montecarlo/) samples,
// runs in parallel, records and summarises; cli/takeoff_binding.cpp binds it to the simulator.
#include <iostream>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "cli/takeoff_binding.hpp"
#include "montecarlo/command.hpp"

namespace {

int run_mc(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  hale::mc::CampaignOptions options;
  hale::mc::add_campaign_options(desc, options);
  po::variables_map vm;
  if (!hale::cli::parse_options(
          "mc", "--campaign FILE [--runs N] [--threads K] [--out DIR] [--resume] ...", desc, args,
          vm))
    return 0;
  return hale::mc::run_campaign_command(options, hale::cli::bind_takeoff, std::cout);
}
}  // namespace

HALE_REGISTER_VERB("mc", "run a Monte-Carlo campaign of closed-loop simulations", run_mc);
