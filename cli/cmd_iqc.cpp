// hale iqc: guaranteed finite-horizon worst-case bounds of an uncertain LTV system (the
// analytic half of the toolkit). Infeasibility is a result (feasible: false with a reason),
// never an error; bad input exits with code 2.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <iostream>

#include "cli/app/requests.hpp"
#include "cli/command.hpp"
#include "cli/options.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "iqc/analysis.hpp"
#include "iqc/example_system.hpp"
#include "iqc/problem_file.hpp"

namespace {

using hale::iqc::AnalysisProblem;
using hale::iqc::AnalysisResult;

void print_summary(const AnalysisResult& r, const AnalysisProblem& p, const std::string& label) {
  std::cout << label;
  if (r.feasible) {
    std::cout << "bound " << r.bound << " (gamma " << r.gamma << " x disturbance norm "
              << p.disturbance_norm << ")";
  } else {
    std::cout << "infeasible: " << r.reason;
  }
  std::cout << "; nominal gamma " << r.nominal_gamma;
  if (r.sampled_lower > 0.0) std::cout << ", best sampled static member " << r.sampled_lower;
  std::cout << ", " << r.riccati_solves << " Riccati solves, " << r.seconds << " s\n";
  if (!r.warning.empty()) std::cerr << "hale iqc: warning: " << label << r.warning << "\n";
}

void write_worst_case(const std::string& path, const AnalysisProblem& p, const AnalysisResult& r) {
  const hale::app::WorstCaseTable table = hale::app::worst_case_table(p, r);
  hale::write_csv_file(path, table.columns, table.values);
}

int run_iqc(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  po::variables_map vm;
  std::string problem_file, sweep_bound, sweep_horizon, worst_out, example_dir;
  double bound = -1.0;
  int threads = 0;
  std::vector<std::string> sets;
  desc.add_options()("problem", po::value(&problem_file), "problem file (YAML)")(
      "bound", po::value(&bound), "uncertainty bound b (overrides the problem file)")(
      "sweep-bound", po::value(&sweep_bound), "sweep b over START:STEP:STOP")(
      "sweep-horizon", po::value(&sweep_horizon),
      "sweep the horizon length T - t0 over START:STEP:STOP")(
      "worst-case-out", po::value(&worst_out), "write the worst-case disturbance (CSV)")(
      "threads", po::value(&threads), "OpenMP threads for the optimiser population")(
      "set", po::value(&sets)->composing(), "override a problem value: key.path=value")(
      "json", "print a JSON record instead of a summary")(
      "nominal", "analyse the nominal system (Delta = 0: the plant from d to e) exactly")(
      "write-example", po::value(&example_dir),
      "write the 20-state LTV example problem into a folder and exit");
  if (!hale::cli::parse_options("iqc",
                                "--problem FILE [options]\n\n"
                                "The problem file, the system file (.mat) and every key with its "
                                "default: docs/iqc-problem-format.md;\nthe method and its "
                                "measurements: docs/iqc.md.",
                                desc, args, vm))
    return 0;
  // An option that would be ignored is an error: it cannot have meant nothing.
  if (!example_dir.empty() && vm.size() > 1)
    throw hale::InputError("hale iqc: --write-example DIR takes no other options");
  if (!example_dir.empty()) {
    hale::iqc::write_example_problem(example_dir);
    std::cerr << "wrote " << example_dir << "/example_ltv20.mat and example_ltv20.yaml\n";
    return 0;
  }
  if (problem_file.empty()) throw hale::InputError("hale iqc: --problem FILE is required");
  const bool bound_given = vm.count("bound") > 0;
  if (bound_given) hale::iqc::check_uncertainty_bound(bound, "--bound");
  if (vm.count("threads") > 0) hale::iqc::check_threads_option(threads, "--threads");
  if (!sweep_bound.empty() && !sweep_horizon.empty())
    throw hale::InputError("hale iqc: give --sweep-bound or --sweep-horizon, not both");
  if (bound_given && !sweep_bound.empty())
    throw hale::InputError("hale iqc: give --bound or --sweep-bound, not both");
  const bool nominal = vm.count("nominal") > 0;
  if (nominal && (bound_given || !sweep_bound.empty()))
    throw hale::InputError(
        "hale iqc: --nominal analyses Delta = 0; it takes no --bound or --sweep-bound");
  if (!worst_out.empty() && (!sweep_bound.empty() || !sweep_horizon.empty()))
    throw hale::InputError("hale iqc: --worst-case-out needs a single analysis, not a sweep");
  if (!worst_out.empty()) hale::check_output_file_option(worst_out, "--worst-case-out");

  hale::iqc::LoadedProblem loaded =
      hale::iqc::load_problem(problem_file, hale::cli::collect_overrides(sets));
  AnalysisProblem& base = loaded.problem;
  if (threads > 0) base.settings.optimizer.threads = threads;
  if (bound_given || !sweep_bound.empty()) hale::app::require_settable_bound(base, problem_file);
  if (bound_given) base.uncertainty.set_bound(bound);
  // The uncertainty channels dropped: the nominal gain d -> e, exactly (Gramian), with the
  // problem's settings.
  if (nominal) base = hale::iqc::nominal_part(base);

  const bool json = vm.count("json") > 0;
  if (sweep_bound.empty() && sweep_horizon.empty()) {
    const AnalysisResult r = hale::iqc::analyse(base);
    nlohmann::json j = hale::iqc::to_json(r, base);
    j["problem"] = loaded.problem_file;
    if (!worst_out.empty()) {
      write_worst_case(worst_out, base, r);
      j["worst_case_out"] = worst_out;
    }
    if (json) {
      std::cout << j.dump(2) << "\n";
    } else {
      print_summary(r, base, "");
    }
    return 0;
  }

  const bool over_bound = !sweep_bound.empty();
  const std::vector<double> values = over_bound
                                         ? hale::iqc::parse_range(sweep_bound, "--sweep-bound")
                                         : hale::iqc::parse_range(sweep_horizon, "--sweep-horizon");
  // Horizon sweeps give the length T - t0 of the horizon (the time after its start, e.g. after
  // release for the takeoff problem).
  std::vector<AnalysisProblem> problems;
  for (double v : values) {
    AnalysisProblem p = base;
    if (over_bound) {
      hale::iqc::check_uncertainty_bound(v, "--sweep-bound " + sweep_bound);
      p.uncertainty.set_bound(v);
    } else {
      if (!(v > 0.0))
        throw hale::InputError("--sweep-horizon", "", sweep_horizon, "horizon lengths > 0");
      p.horizon.tf_s = base.horizon.t0_s + v;
      hale::iqc::validate_horizon(p, "--sweep-horizon");
    }
    problems.push_back(std::move(p));
  }
  std::vector<double> final_times;
  for (const auto& p : problems) final_times.push_back(p.horizon.tf_s);
  std::cerr << (over_bound ? "sweep over b: " : "sweep over the horizon: ") << values.size()
            << " analyses ...\n";
  const std::vector<AnalysisResult> results = over_bound
                                                  ? hale::iqc::sweep_bound(base, values)
                                                  : hale::iqc::sweep_final_time(base, final_times);
  nlohmann::json records = nlohmann::json::array();
  double largest_feasible = -1.0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double v = values[k];
    const AnalysisResult& r = results[k];
    nlohmann::json j = hale::iqc::to_json(r, problems[k]);
    if (over_bound) {
      j["uncertainty_bound"] = v;
    } else {
      j["final_time_s"] = problems[k].horizon.tf_s;
      j["horizon_length_s"] = v;
    }
    records.push_back(j);
    if (r.feasible) largest_feasible = std::max(largest_feasible, v);
    if (!json)
      print_summary(r, problems[k],
                    std::string(over_bound ? "b = " : "T - t0 = ") + std::to_string(v) + ": ");
  }
  if (json) {
    nlohmann::json out;
    out["problem"] = loaded.problem_file;
    out["sweep"] = over_bound ? "bound" : "horizon";
    out["records"] = records;
    out[over_bound ? "largest_feasible_bound" : "largest_feasible_horizon_length_s"] =
        largest_feasible >= 0.0 ? nlohmann::json(largest_feasible) : nlohmann::json(nullptr);
    std::cout << out.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

HALE_REGISTER_VERB("iqc", "guaranteed worst-case bound of an uncertain LTV system (IQC)", run_iqc);
