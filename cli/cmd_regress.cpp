// hale regress: compares a run's time history with a gold-standard baseline, channel by channel,
// or, when the baseline is a study folder (study.json), a study's guarantees, Monte-Carlo
// statistics and claims with the baseline study's (cli/study/study_regression.hpp).
// Exit 0: everything inside its tolerance; 1: a regression; 2: bad input.
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "cli/study/study_regression.hpp"
#include "common/error.hpp"
#include "sim/regression.hpp"

namespace {

int regress_study(const std::string& baseline, const std::string& run, std::string tolerance) {
  namespace st = hale::study;
  if (tolerance.empty() && std::filesystem::exists(baseline + "/tolerance.yaml"))
    tolerance = baseline + "/tolerance.yaml";
  const st::StudyTolerances tol =
      tolerance.empty() ? st::StudyTolerances{} : st::load_study_tolerances(tolerance);
  if (!st::is_study_dir(run))
    throw hale::InputError(run + "/study.json", "", "",
                           "a study folder like the baseline " + baseline);
  const auto result =
      st::compare_studies(st::load_study_document(baseline), st::load_study_document(run), tol);
  int failed = 0;
  std::cout << std::left << std::setw(56) << "quantity" << std::setw(14) << "baseline"
            << std::setw(14) << "run" << std::setw(12) << "allowed"
            << "result\n";
  for (const auto& c : result) {
    failed += c.passed ? 0 : 1;
    std::cout << std::setw(56) << c.quantity << std::setw(14) << std::setprecision(6) << c.baseline
              << std::setw(14) << c.run << std::setw(12) << std::setprecision(3) << c.allowed
              << (c.passed ? c.verdict : "REGRESSION (" + c.verdict + ")") << "\n";
  }
  std::cout << result.size() - static_cast<std::size_t>(failed) << " passed, " << failed
            << " failed\n";
  return failed == 0 ? 0 : 1;
}

int run_regress(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  std::string baseline, run, tolerance;
  desc.add_options()("baseline", po::value(&baseline)->required(),
                     "baseline folder: a run (timeseries.csv) or a study (study.json)")(
      "run", po::value(&run)->required(), "folder of the run or study to check")(
      "tolerance", po::value(&tolerance),
      "tolerance YAML (default: the baseline's tolerance.yaml if present)");
  po::variables_map vm;
  if (!hale::cli::parse_options("regress", "--baseline DIR --run DIR [--tolerance FILE]", desc,
                                args, vm))
    return 0;
  if (hale::study::is_study_dir(baseline)) return regress_study(baseline, run, tolerance);
  const std::string bfile = baseline + "/timeseries.csv";
  const std::string rfile = run + "/timeseries.csv";
  if (tolerance.empty() && std::filesystem::exists(baseline + "/tolerance.yaml"))
    tolerance = baseline + "/tolerance.yaml";
  const hale::sim::ToleranceSet tol =
      tolerance.empty() ? hale::sim::ToleranceSet{} : hale::sim::load_tolerances(tolerance);
  const auto result =
      hale::sim::compare_histories(hale::read_csv(bfile), bfile, hale::read_csv(rfile), rfile, tol);
  int failed = 0;
  std::cout << std::left << std::setw(34) << "channel" << std::setw(14) << "rel_l2" << std::setw(12)
            << "limit" << std::setw(14) << "peak" << std::setw(12) << "limit"
            << "result\n";
  for (const auto& c : result) {
    failed += c.passed ? 0 : 1;
    std::cout << std::setw(34) << c.channel << std::setw(14) << std::setprecision(4)
              << c.relative_l2 << std::setw(12) << c.tolerance.relative_l2 << std::setw(14)
              << c.peak << std::setw(12)
              << (c.tolerance.peak < 0 ? std::string("-") : std::to_string(c.tolerance.peak))
              << (c.passed ? "ok" : "REGRESSION") << "\n";
  }
  std::cout << result.size() - static_cast<std::size_t>(failed) << " passed, " << failed
            << " failed\n";
  return failed == 0 ? 0 : 1;
}
}  // namespace

HALE_REGISTER_VERB("regress",
                   "compare a run with a gold-standard baseline (control-law regression)",
                   run_regress);
