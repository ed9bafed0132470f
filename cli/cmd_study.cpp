// hale study: the takeoff analysis of the reference paper end to end (cli/study/study.hpp).
#include <iostream>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "cli/study/study.hpp"
#include "common/error.hpp"

namespace {
int run_study(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  std::string config = "data/studies/takeoff.yaml";
  hale::study::StudyOptions o;
  std::vector<std::string> sets;
  desc.add_options()("config", po::value(&config)->default_value(config),
                     "study file (YAML, docs/study.md)")(
      "out", po::value(&o.out_dir)->required(), "study folder (one subfolder per step, report.md)")(
      "resume", "continue the study in --out from its last finished step")(
      "threads", po::value(&o.threads), "threads for the IQC population and the Monte-Carlo runs")(
      "set", po::value(&sets)->composing(),
      "override a study value: key.path=value (monte_carlo.runs=100)")(
      "no-figures", "skip the figures (no python3/matplotlib)")("quiet",
                                                                "no progress bar for the campaign");
  po::variables_map vm;
  if (!hale::cli::parse_options("study", "[--config FILE] --out DIR [--resume]", desc, args, vm))
    return 0;
  o.resume = vm.count("resume") > 0;
  o.figures = vm.count("no-figures") == 0;
  o.quiet = vm.count("quiet") > 0;
  if (o.threads < 0) throw hale::InputError("--threads", "", std::to_string(o.threads), "K >= 1");
  const auto c = hale::study::load_study_config(config, hale::cli::collect_overrides(sets));
  return hale::study::run_study(c, o, std::cerr);
}
}  // namespace

HALE_REGISTER_VERB("study",
                   "the takeoff study end to end: IQC bounds against Monte-Carlo, figures, report",
                   run_study);
