// hale worst-case: the lower bound beside the IQC upper bound at one disk bound b. The search
// in the closed-loop nonlinear simulation (and the exact worst case over the Delta family of the
// linear analysis model) for the largest altitude deviation at T; the worst realisation is
// written so that `hale sim` replays it bit for bit (docs/worstcase.md).
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "cli/search_space.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "iqc/analysis.hpp"
#include "iqc/problem_file.hpp"
#include "sim/scenario.hpp"
#include "worstcase/sandwich.hpp"

namespace {
namespace wc = hale::worstcase;

void read_envelope(const std::string& file, wc::TakeoffSearchSettings& s) {
  const hale::CsvTable t = hale::read_csv(file);
  t.allow_only(file, {"time_s", "bound_m"});
  const Eigen::VectorXd times = t.col("time_s", file);
  const Eigen::VectorXd bounds = t.col("bound_m", file);
  for (Eigen::Index i = 0; i < times.size(); ++i) {
    if (i > 0 && !(times(i) > times(i - 1)))
      throw hale::InputError(file, "time_s", std::to_string(times(i)), "strictly increasing times");
    if (!(bounds(i) > 0.0) || !std::isfinite(bounds(i)))
      throw hale::InputError(file, "bound_m", std::to_string(bounds(i)), "finite bounds > 0");
    s.envelope_times_s.push_back(times(i));
    s.envelope_m.push_back(bounds(i));
  }
  if (times.size() < 1) throw hale::InputError(file, "rows", "0", "at least one envelope point");
}

void print(const wc::Sandwich& s) {
  std::cout << "b = " << s.b << ":\n  IQC upper bound     "
            << (s.iqc_feasible ? std::to_string(s.upper_m) + " m" : "none (" + s.iqc_reason + ")")
            << "\n  linear lower bound  " << s.linear.bound << " m ("
            << s.linear.best.delta.describe() << ")\n";
  if (s.nonlinear) {
    const auto& n = *s.nonlinear;
    std::cout << "  nonlinear lower     " << s.nonlinear_lower_m
              << " m (dh(T) = " << n.best.evaluation.deviation_m << " m, "
              << (n.best.realisation.gust ? "1-cos gust" : "wind series") << ", "
              << n.best.realisation.delta.describe() << ", " << n.best.evaluation.status << ")\n";
    std::cout << "  " << n.simulations << " simulations, " << n.seconds << " s\n";
    for (const auto& l : n.log) std::cout << "    " << l << "\n";
  }
  if (std::isfinite(s.gap())) std::cout << "  gap (upper - lower) / upper = " << s.gap() << "\n";
}

int run_worst_case(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  std::string problem_file, scenario_file, campaign_file, out, objective = "final", envelope_file;
  double bound = -1.0;
  int threads = 0;
  int nodes = 41;
  int iterations = 4;
  std::vector<std::string> sets;
  desc.add_options()("problem", po::value(&problem_file)->required(),
                     "IQC analysis problem (hale linearize)")(
      "scenario", po::value(&scenario_file),
      "scenario of the nonlinear search (none: the linear search only)")(
      "campaign", po::value(&campaign_file),
      "campaign: the 1-cos family's energy and gradients, parameter ranges")(
      "vary-parameters",
      "also search the campaign's other dispersions (airspeed, aerodynamic factors)")(
      "bound", po::value(&bound), "disk bound b (default: the problem file's)")(
      "objective", po::value(&objective),
      "final (|dh(T)|) or envelope (max |dh(t)| / envelope(t))")(
      "envelope", po::value(&envelope_file), "CSV with time_s, bound_m (objective envelope)")(
      "nodes", po::value(&nodes), "nodes of the piecewise-linear wind (>= 2)")(
      "iterations", po::value(&iterations), "wind ascent iterations per round")(
      "threads", po::value(&threads), "threads (0: all cores)")(
      "set", po::value(&sets)->composing(),
      "override a model value: scenario.|aircraft.|fcs.<path>=<value>")(
      "out", po::value(&out)->required(),
      "output folder (summary.json, worst/ with the replayable realisation)")(
      "json", "print the summary as JSON on stdout");
  po::variables_map vm;
  if (!hale::cli::parse_options(
          "worst-case", "--problem FILE --out DIR [--scenario FILE] [--campaign FILE] [--bound b]",
          desc, args, vm))
    return 0;
  if (nodes < 2 || nodes > 2001)
    throw hale::InputError("--nodes", "", std::to_string(nodes), "2 to 2001 nodes");
  if (iterations < 0 || iterations > 100)
    throw hale::InputError("--iterations", "", std::to_string(iterations), "0 to 100");
  if (threads < 0) throw hale::InputError("--threads", "", std::to_string(threads), "a count >= 0");
  if (objective != "final" && objective != "envelope")
    throw hale::InputError("--objective", "", objective, "final or envelope");
  if (objective == "envelope" && envelope_file.empty())
    throw hale::InputError("--envelope", "", "<missing>",
                           "an envelope CSV for --objective envelope");
  if (vm.count("vary-parameters") && campaign_file.empty())
    throw hale::InputError("--vary-parameters", "", "",
                           "a --campaign whose dispersions give the ranges");
  // The search's Delta is the disk's: the parameter blocks `hale linearize` writes beside it (the
  // derivative factors, fixed bounds) are taken out; --vary-parameters varies the factors in the
  // nonlinear simulation instead.
  const hale::iqc::AnalysisProblem loaded = hale::iqc::load_problem(problem_file).problem;
  const hale::iqc::AnalysisProblem p =
      hale::iqc::without_blocks(loaded, hale::iqc::fixed_bound_blocks(loaded));
  if (vm.count("bound"))
    hale::cli::require_option_in("worst-case", "--bound", bound, 0.0, 0.999, "");
  double b = bound;
  if (!vm.count("bound"))
    for (const auto& blk : p.uncertainty.blocks())
      if (blk->has_bound()) b = blk->bound();
  if (!(b >= 0.0 && b < 1.0))
    throw hale::InputError("--bound", "", std::to_string(b), "a disk bound in [0, 1)");

  wc::TakeoffSearchSettings s;
  s.threads = threads;
  s.nodes = nodes;
  s.ascent_iterations = iterations;
  if (!scenario_file.empty()) {
    s.scenario_file = scenario_file;
    (void)wc::wind_direction_of(p);  // a problem whose disturbance is no wind: bad input, now
    s.model_overrides = hale::cli::collect_overrides(sets);
    hale::sim::check_override_documents(s.model_overrides);
    if (!campaign_file.empty())
      hale::cli::apply_campaign(campaign_file, scenario_file, vm.count("vary-parameters") > 0, s);
    if (objective == "envelope") {
      s.objective = wc::SearchObjective::kEnvelopeRatio;
      read_envelope(envelope_file, s);
    }
  }
  hale::prepare_output_folder(out, "--out");
  hale::check_output_file(out + "/summary.json");
  std::cerr << "hale worst-case: b = " << b << (scenario_file.empty() ? " (linear model only)" : "")
            << "\n";
  const wc::Sandwich sw = wc::sandwich_at(p, b, s);
  nlohmann::json j = wc::to_json(sw);
  if (sw.nonlinear) {
    wc::complete_search_settings(p, b, s);
    wc::write_realisation(s, *sw.nonlinear, sw.nonlinear->best, out + "/worst");
    j["replay"] = wc::replay_command(s, sw.nonlinear->best.realisation, out + "/worst");
  }
  hale::write_text_file(out + "/summary.json", j.dump(2) + "\n");
  if (vm.count("json")) {
    std::cout << j.dump(2) << "\n";
  } else {
    print(sw);
    std::cout << "wrote " << out << "/summary.json"
              << (sw.nonlinear ? " and " + out + "/worst/" : "") << "\n";
  }
  return 0;
}
}  // namespace

HALE_REGISTER_VERB("worst-case", "search the worst trajectory: lower bounds beside the IQC bound",
                   run_worst_case);
