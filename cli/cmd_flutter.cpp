// hale flutter: aeroelastic stability sweep of a clamped wing over airspeed at fixed density
// (V-g / V-f data and the flutter speed), for a wing data file (data/goland) or the clamped right
// wing of an aircraft.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "linearize/flutter.hpp"

namespace {

namespace lin = hale::linearize;

constexpr double kSeaLevelDensityKgpm3 = 1.225;  // ISA, for EAS and the aircraft default

struct FlutterRequest {
  std::string wing_file, aircraft_file, surface, method, out;
  int modes = 0;
  double density_kgpm3 = -1.0;  // < 0: the input's default
  double airspeed_min_mps = -1.0, airspeed_max_mps = -1.0;
  int points = 0;
  std::vector<std::string> sets;
};

// The model and the sweep options, file defaults first, then the command line.
std::pair<lin::FlutterModel, lin::FlutterSweepOptions> build(const FlutterRequest& r) {
  hale::Overrides overrides = hale::cli::collect_overrides(r.sets);
  lin::FlutterSweepOptions o;
  o.method = r.method == "pk" ? lin::FlutterMethod::pk : lin::FlutterMethod::state_space;
  if (!r.wing_file.empty()) {
    if (r.modes > 0) overrides.push_back({"structure.modes", std::to_string(r.modes)});
    lin::WingDataFile wing = lin::load_wing_data_file(r.wing_file, overrides);
    o.density_kgpm3 = wing.density_kgpm3;
    o.airspeed_min_mps = wing.airspeed_min_mps;
    o.airspeed_max_mps = wing.airspeed_max_mps;
    o.airspeed_points = wing.airspeed_points;
    if (r.density_kgpm3 >= 0.0) o.density_kgpm3 = r.density_kgpm3;
    if (r.airspeed_min_mps > 0.0) o.airspeed_min_mps = r.airspeed_min_mps;
    if (r.airspeed_max_mps > 0.0) o.airspeed_max_mps = r.airspeed_max_mps;
    if (r.points > 0) o.airspeed_points = r.points;
    return {std::move(wing.model), o};
  }
  o.density_kgpm3 = r.density_kgpm3 >= 0.0 ? r.density_kgpm3 : kSeaLevelDensityKgpm3;
  o.airspeed_min_mps = r.airspeed_min_mps > 0.0 ? r.airspeed_min_mps : 1.0;
  o.airspeed_max_mps = r.airspeed_max_mps > 0.0 ? r.airspeed_max_mps : 100.0;
  o.airspeed_points = r.points > 0 ? r.points : 100;
  return {lin::aircraft_clamped_wing_model(r.aircraft_file, overrides, r.surface,
                                           r.modes > 0 ? r.modes : 6),
          o};
}

std::string csv_text(const lin::FlutterSweep& sweep) {
  std::ostringstream text;
  std::vector<std::string> columns = {"airspeed_mps"};
  const auto n = static_cast<Eigen::Index>(sweep.modes.size());
  const auto rows = static_cast<Eigen::Index>(sweep.airspeed_mps.size());
  Eigen::MatrixXd values(rows, 1 + 2 * n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto& m = sweep.modes[static_cast<std::size_t>(j)];
    const std::string id = "mode" + std::to_string(j + 1);
    text << "# " << id << ": " << m.label << "\n";
    columns.push_back(id + "_frequency_radps");
    columns.push_back(id + "_damping_ratio");
    for (Eigen::Index i = 0; i < rows; ++i) {
      values(i, 1 + 2 * j) = m.frequency_radps[static_cast<std::size_t>(i)];
      values(i, 2 + 2 * j) = m.damping_ratio[static_cast<std::size_t>(i)];
    }
  }
  for (Eigen::Index i = 0; i < rows; ++i)
    values(i, 0) = sweep.airspeed_mps[static_cast<std::size_t>(i)];
  hale::write_csv(text, columns, values);
  return text.str();
}

nlohmann::json instability_json(const lin::Instability* i, double density_kgpm3) {
  if (i == nullptr) return nullptr;
  return {{"mode", i->mode + 1},
          {"label", i->label},
          {"airspeed_mps", i->airspeed_mps},
          {"equivalent_airspeed_mps",
           i->airspeed_mps * std::sqrt(density_kgpm3 / kSeaLevelDensityKgpm3)},
          {"frequency_radps", i->frequency_radps},
          {"frequency_hz", i->frequency_radps / (2.0 * std::numbers::pi)}};
}

void print_text(const lin::FlutterModel& model, const lin::FlutterSweepOptions& o,
                const lin::FlutterSweep& sweep) {
  std::cout << model.name << ": " << sweep.modes.size() << " modes, " << model.strips.size()
            << " strips, clamped at the root; density " << o.density_kgpm3 << " kg/m^3, "
            << (o.method == lin::FlutterMethod::pk ? "p-k (exact Theodorsen)"
                                                   : "state space (Wagner lags)")
            << "\n";
  std::cout << "mode  in-vacuo (rad/s)  label\n" << std::fixed << std::setprecision(2);
  for (std::size_t j = 0; j < sweep.modes.size(); ++j)
    std::cout << std::setw(4) << j + 1 << "  " << std::setw(16)
              << std::sqrt(
                     model.stiffness_ff(static_cast<Eigen::Index>(j),
                                        static_cast<Eigen::Index>(j)) /
                     model.mass_ff(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)))
              << "  " << sweep.modes[j].label << "\n";
  const auto eas = [&](double v) { return v * std::sqrt(o.density_kgpm3 / kSeaLevelDensityKgpm3); };
  if (const auto* f = sweep.flutter())
    std::cout << "flutter: " << std::setprecision(2) << f->airspeed_mps << " m/s (EAS "
              << eas(f->airspeed_mps) << " m/s), " << f->frequency_radps << " rad/s ("
              << std::setprecision(3) << f->frequency_radps / (2.0 * std::numbers::pi)
              << " Hz), mode " << f->mode + 1 << " (" << f->label << ")\n";
  else
    std::cout << "flutter: none up to " << std::setprecision(2) << o.airspeed_max_mps
              << " m/s (EAS " << eas(o.airspeed_max_mps) << " m/s)\n";
  if (const auto* d = sweep.divergence())
    std::cout << "divergence: " << std::setprecision(2) << d->airspeed_mps << " m/s, mode "
              << d->mode + 1 << " (" << d->label << ")\n";
}

int run_flutter(const std::vector<std::string>& args) {
  namespace po = hale::cli::po;
  po::options_description desc("options");
  FlutterRequest r;
  desc.add_options()("wing", po::value(&r.wing_file),
                     "wing data file (data/goland/goland-wing.yaml)")(
      "aircraft", po::value(&r.aircraft_file),
      "aircraft YAML file: its right wing, clamped at the root")(
      "surface", po::value(&r.surface)->default_value("wing"),
      "the aircraft's lifting surface on the beam")(
      "modes", po::value(&r.modes),
      "bending and torsion modes kept (default: the wing file's, 6 for an aircraft)")(
      "density", po::value(&r.density_kgpm3),
      "air density [kg/m^3] (default: the wing file's, 1.225 for an aircraft)")(
      "airspeed-min", po::value(&r.airspeed_min_mps), "lowest airspeed [m/s] (default: file, 1)")(
      "airspeed-max", po::value(&r.airspeed_max_mps),
      "highest airspeed [m/s] (default: file, 100)")(
      "points", po::value(&r.points), "airspeeds in the sweep, evenly spaced (default: file, 100)")(
      "method", po::value(&r.method)->default_value("state-space"),
      "state-space (Wagner lag states) or pk (p-k with Theodorsen's exact C(k))")(
      "out", po::value(&r.out), "CSV of airspeed, frequency and damping ratio per mode")(
      "set", po::value(&r.sets)->composing(), "override a data value: <path>=<value>")(
      "json", "print JSON on stdout");
  po::variables_map vm;
  if (!hale::cli::parse_options("flutter", "(--wing FILE | --aircraft FILE) [--out CSV] [--json]",
                                desc, args, vm))
    return 0;
  if (r.wing_file.empty() == r.aircraft_file.empty())
    throw hale::InputError("", "--wing/--aircraft", r.wing_file + r.aircraft_file,
                           "exactly one of --wing FILE and --aircraft FILE");
  if (r.method != "state-space" && r.method != "pk")
    throw hale::InputError("", "--method", r.method, "state-space or pk");
  if (vm.count("modes"))
    hale::cli::require_option_in("flutter", "--modes", r.modes, 1, 100, "modes");
  if (vm.count("density"))
    hale::cli::require_option_in("flutter", "--density", r.density_kgpm3, 0.0, 100.0, "kg/m^3");
  if (vm.count("airspeed-min"))
    hale::cli::require_option_in("flutter", "--airspeed-min", r.airspeed_min_mps, 1e-3, 1e4, "m/s");
  if (vm.count("airspeed-max"))
    hale::cli::require_option_in("flutter", "--airspeed-max", r.airspeed_max_mps, 1e-3, 1e4, "m/s");
  if (vm.count("points"))
    hale::cli::require_option_in("flutter", "--points", r.points, 2, 100000, "points");
  if (!r.out.empty()) hale::check_output_file_option(r.out, "--out");

  const auto [model, options] = build(r);
  std::cerr << "hale flutter: " << model.name << ", " << options.airspeed_points
            << " airspeeds from " << options.airspeed_min_mps << " to " << options.airspeed_max_mps
            << " m/s\n";
  const lin::FlutterSweep sweep = lin::flutter_sweep(model, options);
  if (!r.out.empty()) hale::write_text_file(r.out, csv_text(sweep));

  if (vm.count("json")) {
    nlohmann::json modes = nlohmann::json::array();
    for (std::size_t j = 0; j < sweep.modes.size(); ++j) {
      const auto k = static_cast<Eigen::Index>(j);
      modes.push_back({{"mode", j + 1},
                       {"label", sweep.modes[j].label},
                       {"in_vacuo_frequency_radps",
                        std::sqrt(model.stiffness_ff(k, k) / model.mass_ff(k, k))}});
    }
    nlohmann::json inst = nlohmann::json::array();
    for (const auto& i : sweep.instabilities)
      inst.push_back(instability_json(&i, options.density_kgpm3));
    std::cout
        << nlohmann::json{{"model", model.name},
                          {"method", r.method},
                          {"density_kgpm3", options.density_kgpm3},
                          {"airspeed_min_mps", options.airspeed_min_mps},
                          {"airspeed_max_mps", options.airspeed_max_mps},
                          {"airspeed_points", options.airspeed_points},
                          {"strips", model.strips.size()},
                          {"modes", modes},
                          {"flutter", instability_json(sweep.flutter(), options.density_kgpm3)},
                          {"divergence",
                           instability_json(sweep.divergence(), options.density_kgpm3)},
                          {"instabilities", inst},
                          {"csv", r.out.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.out)}}
               .dump(2)
        << "\n";
    return 0;
  }
  print_text(model, options, sweep);
  if (!r.out.empty()) std::cout << "wrote " << r.out << "\n";
  return 0;
}

}  // namespace

HALE_REGISTER_VERB("flutter",
                   "aeroelastic stability sweep of a clamped wing: V-g, V-f, flutter speed",
                   run_flutter);
