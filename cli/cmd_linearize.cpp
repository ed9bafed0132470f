// hale linearize: the linear time-varying takeoff model and the IQC analysis interconnection
// (plant.mat, analysis.mat, problem.yaml, summary.json), ready for `hale iqc --problem`.
#include <iomanip>
#include <iostream>

#include "cli/app/requests.hpp"
#include "cli/command.hpp"
#include "cli/options.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "linearize/takeoff_analysis.hpp"
#include "sim/scenario.hpp"

namespace {
int run_linearize(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  std::string scenario_file, out, campaign, reduction;
  int order = 0;
  double grid = 0.05, bound = 0.51, energy = 0.0, airspeed = 0.0, extra_delay = 0.0;
  std::vector<std::string> sets;
  desc.add_options()("scenario", po::value(&scenario_file)->required(), "scenario YAML file")(
      "out", po::value(&out)->required(), "output folder")(
      "order", po::value(&order)->default_value(0),
      "reduce the analysis model to this order (0: no reduction)")(
      "reduction", po::value(&reduction)->default_value("groups"),
      "how: groups (residualise physical state groups, fastest first), balanced (a constant "
      "balanced projection over the horizon, weak coordinates residualised) or "
      "balanced-truncated")("grid-s", po::value(&grid)->default_value(0.05),
                            "time step of the LTV grid [s]")(
      "bound", po::value(&bound)->default_value(0.51), "disk bound b written into problem.yaml")(
      "campaign", po::value(&campaign),
      "campaign whose gusts the wind scaling must cover (default: ../campaigns/<scenario name>)")(
      "gust-energy", po::value(&energy), "gust energy E_g [m^3/s^2] (overrides the campaign)")(
      "gust-airspeed-mps", po::value(&airspeed), "airspeed the gust is met at [m/s] (overrides)")(
      "extra-delay-s", po::value(&extra_delay)->default_value(0.0),
      "added to every sensor delay [s]")(
      "set", po::value(&sets)->composing(),
      "override a data value: scenario.|aircraft.|fcs.<path>=<value>")(
      "no-parameter-channels",
      "no LFT channels for the derivative factors the campaign disperses (the disk only)")(
      "reference-trajectory",
      "fly the trajectory with the derivative factors at 1 and linearise the aircraft with its "
      "factors along it (what a closed parameter channel gives)")(
      "json", "print the summary as JSON on stdout");
  po::variables_map vm;
  if (!hale::cli::parse_options("linearize", "--scenario FILE --out DIR [--order N] [--grid-s DT]",
                                desc, args, vm))
    return 0;
  hale::app::LinearizeRequest request;
  request.order = order;
  request.reduction = reduction;
  request.grid_s = grid;
  request.bound = bound;
  if (vm.count("campaign")) request.campaign_file = campaign;
  if (vm.count("gust-energy")) request.gust_energy_m3ps2 = energy;
  if (vm.count("gust-airspeed-mps")) request.gust_airspeed_mps = airspeed;
  request.extra_delay_s = extra_delay;
  request.parameter_channels = vm.count("no-parameter-channels") == 0;
  request.reference_trajectory = vm.count("reference-trajectory") > 0;
  hale::app::check_linearize_request(request);
  hale::prepare_output_folder(out, "--out");  // before the analysis, not after it
  const auto scenario = hale::sim::load_scenario(scenario_file, hale::cli::collect_overrides(sets));
  const hale::linearize::TakeoffAnalysisSettings s =
      hale::app::takeoff_analysis_settings(request, scenario_file, scenario);
  std::cerr << "hale linearize: " << scenario_file << ", grid " << grid << " s\n";
  const auto a = hale::linearize::analyse_takeoff(scenario, s);
  hale::linearize::write_takeoff_analysis(a, s, out);
  if (vm.count("json")) {
    std::cout << hale::linearize::summary_json(a, s).dump(2) << "\n";
    return a.ok ? 0 : 1;
  }
  if (!a.ok) {
    std::cout << "failed: " << a.reason << "\n";
    return 1;
  }
  const auto& m = a.reduced.models.front();
  std::cout << std::setprecision(5);
  std::cout << "horizon [" << a.t0_s << ", " << a.tf_s << "] s, " << a.grid.size()
            << " grid points, "
            << "linearised in " << a.linearisation_s << " s\n";
  std::cout << "states: plant " << a.plant.points.front().model.nx() << ", closed loop "
            << a.loop_full.models.front().nx() << ", needed by the channels "
            << a.loop.models.front().nx() << ", analysis model " << m.nx() << "\n";
  if (m.nx() < a.loop.models.front().nx()) {
    if (!a.plan.residualised_groups.empty()) {
      std::cout << "residualised:";
      for (const auto& g : a.plan.residualised_groups) std::cout << " " << g << ";";
      std::cout << "\n";
    } else if (a.balanced.coordinates.singular_values.size() > 0) {
      std::cout << "balanced: " << a.balanced.coordinates.kept << " coordinates kept of "
                << a.balanced.coordinates.singular_values.size() << "\n";
    }
    std::cout << "reduction error of e(T) relative to the full model: d -> e "
              << a.reduction_d.relative_final << ", w -> e " << a.reduction_w.relative_final
              << "; w -> v (frozen, H-infinity) " << a.v_error_frozen << "\n";
    std::cout << "largest d -> e error over the horizon: " << a.reduction_d.error_envelope << " of "
              << a.reduction_d.full_envelope << " m per m/s*sqrt(s)\n";
  }
  for (const auto& c : a.parameters)
    std::cout << "parameter channel aircraft.uncertainty." << hale::linearize::factor_name(c.factor)
              << "_factor in [" << c.center - c.half_range << ", " << c.center + c.half_range
              << "]: static real delta, |delta| <= 1\n";
  std::cout << "wind input " << a.wind.channel_name << ", ||d|| <= " << a.wind.l2_norm
            << " m/s*sqrt(s) (E_g " << a.wind.energy_m3ps2 << " m^3/s^2 at " << a.wind.airspeed_mps
            << " m/s)\n";
  std::cout << "nominal gain d -> e(T) (Gramian value): " << a.nominal_gain.gain
            << " m per m/s*sqrt(s), bound " << a.nominal_gain.gain * a.wind.l2_norm << " m\n";
  std::cout << "wrote " << out << "/plant.mat, analysis.mat, problem.yaml, summary.json\n";
  return 0;
}
}  // namespace

HALE_REGISTER_VERB("linearize", "linear takeoff model and the IQC analysis interconnection",
                   run_linearize);
