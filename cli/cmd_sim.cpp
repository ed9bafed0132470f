// hale sim: runs a scenario and writes its time history and summary.
#include <iostream>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "common/csv.hpp"
#include "sim/result_io.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace {
int run_sim(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  std::string scenario_file;
  std::string out;
  std::vector<std::string> sets;
  desc.add_options()("scenario", po::value(&scenario_file)->required(), "scenario YAML file")(
      "out", po::value(&out)->required(), "output folder (timeseries.csv, summary.json)")(
      "set", po::value(&sets)->composing(),
      "override a data value: scenario.|aircraft.|fcs.<path>=<value>")(
      "json", "print the summary as JSON on stdout");
  po::variables_map vm;
  if (!hale::cli::parse_options("sim", "--scenario FILE --out DIR [--set key.path=value ...]", desc,
                                args, vm))
    return 0;
  hale::prepare_output_folder(out, "--out");  // before the run, not after it
  for (const char* f : {"/timeseries.csv", "/summary.json"}) hale::check_output_file(out + f);
  const auto scenario = hale::sim::load_scenario(scenario_file, hale::cli::collect_overrides(sets));
  std::cerr << "hale sim: " << scenario_file << " (" << scenario.end_s << " s)\n";
  const auto result = hale::sim::simulate(scenario);
  hale::sim::write_simulation_outputs(result, scenario, out);
  if (vm.count("json")) {
    std::cout << hale::sim::summary_to_json(result, scenario).dump(2) << "\n";
  } else {
    std::cout << "status: " << hale::sim::to_string(result.status)
              << (result.reason.empty() ? "" : " (" + result.reason + ")") << "\n";
    const int h = result.channel("altitude_m");
    if (h >= 0 && result.history.rows() > 0)
      std::cout << "final altitude: " << result.history(result.history.rows() - 1, h)
                << " m at t = " << result.end_time_s << " s\n";
    std::cout << "wrote " << out << "/timeseries.csv and " << out << "/summary.json\n";
  }
  if (result.status == hale::sim::RunStatus::kOk) return 0;
  // Did not reach its end time: a result, not bad input; the outputs up to there are written.
  std::cerr << "hale sim: the run ended with " << hale::sim::to_string(result.status)
            << " at t = " << result.end_time_s << " s of " << scenario.end_s << " s"
            << (result.reason.empty() ? "" : ": " + result.reason) << "\n";
  return hale::cli::kExitRunFailed;
}
}  // namespace

HALE_REGISTER_VERB("sim", "simulate a scenario (time history and summary)", run_sim);
