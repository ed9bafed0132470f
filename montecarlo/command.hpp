#pragma once
// Everything `hale mc` does, so the verb only binds the simulator:
//
//   // cli/cmd_mc.cpp
//   int run_mc(const std::vector<std::string>& args) {
//     hale::mc::CampaignOptions options;
//     po::options_description desc("options");
//     hale::mc::add_campaign_options(desc, options);
//     po::variables_map vm;
//     if (!hale::cli::parse_options("mc", "--campaign FILE [options]", desc, args, vm)) return 0;
//     return hale::mc::run_campaign_command(options, bind_takeoff, std::cout);
//   }
//
// where bind_takeoff(scenario_file) loads the data once and returns the nominal lookup and the
// RunFunction of one takeoff (see montecarlo/run_interface.hpp), and a function that loads the
// data of one case, so that the files the runs read join the campaign's fingerprint.
#include <boost/program_options.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "montecarlo/campaign.hpp"
#include "montecarlo/engine.hpp"
#include "montecarlo/run_interface.hpp"

namespace hale::mc {

struct CampaignOptions {
  std::string campaign_file;
  std::optional<std::int64_t> runs;
  int threads = 0;  // 0: OpenMP default
  std::optional<std::uint64_t> seed;
  std::string out_dir = "results/mc";
  bool resume = false;
  std::optional<std::int64_t> only;
  std::optional<double> bound;
  bool quiet = false;
  bool dry_run = false;
  bool json = false;
  std::vector<std::string> set;  // key.path=value, applied to every run after the file's `set`
};

// --campaign FILE --runs N --threads K --seed S --out DIR --resume --only I --bound VALUE
// --quiet --dry-run --json --set key=value (repeatable).
void add_campaign_options(boost::program_options::options_description& desc,
                          CampaignOptions& options);

// Applies the command-line values to a loaded campaign (InputError for out-of-range values).
void apply_options(Campaign& campaign, const CampaignOptions& options);

struct CampaignBinding {
  NominalLookup nominal;
  RunFunction run;
  std::string data_identity;  // optional: changes when the data change (joins the fingerprint)
  // Optional: loads the data of one case as `run` would (every document after the case's
  // overrides, every file they name) on the calling thread, reading every file afresh (no
  // cache), so that record_data_files() sees them all.
  std::function<void(const RunCase&)> load_data = {};
  // Optional: the channels a run records; the campaign's deviation.channel must be one of them
  // (checked when the campaign loads, not after the reference run). Empty: not checked.
  std::vector<std::string> channels = {};
};
using BindFunction = std::function<CampaignBinding(const std::string& scenario_file)>;

// The data files the campaign's runs read, with their digests, into campaign.data_files
// (relative to the campaign file's folder): binding.load_data of the reference case and of run 0
// under an InputRecorder. Also sets campaign.data_identity from the binding. Without load_data
// the list stays empty.
void record_data_files(Campaign& campaign, const CampaignBinding& binding);

// The campaign as run_campaign_command runs it: bound to its scenario, read, the command-line
// values applied and, with `record_data`, its data files recorded (record_data_files).
Campaign prepare_campaign(const CampaignOptions& options, const BindFunction& bind,
                          CampaignBinding& binding, bool record_data);

// How the campaign is executed: run_campaign on this machine, or run_campaign_mpi across ranks.
struct CampaignExecution {
  std::function<CampaignOutcome(const Campaign&, const RunFunction&, const EngineOptions&)> run =
      run_campaign;
  bool primary = true;  // this process prints and writes (false on MPI ranks other than 0)
};

// Runs the command and returns its exit code: 0 done, 1 the reference run failed, 130
// interrupted (records on disk, continue with --resume). Bad input throws InputError (exit 2),
// as does --resume of a journal started with other data (the message names the changed files).
// --dry-run writes out_dir/samples.csv; --only I prints run I's record as JSON on `out`; both
// happen on the primary process only.
int run_campaign_command(const CampaignOptions& options, const BindFunction& bind,
                         std::ostream& out, const CampaignExecution& execution = {});

}  // namespace hale::mc
