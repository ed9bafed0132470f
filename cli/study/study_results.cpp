// The steps' results and their JSON (study_results.hpp).
#include "cli/study/study_results.hpp"

#include <limits>

#include "common/error.hpp"

namespace hale::study {
namespace {
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A number of a record; null (how JSON writes NaN and infinity) reads as NaN.
double number(const json& j, const char* key) {
  const json& v = j.at(key);
  return v.is_null() ? kNaN : v.get<double>();
}

// A number that may be missing, written as null.
json nullable(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
std::optional<double> nullable_number(const json& j, const char* key) {
  const json& v = j.at(key);
  if (v.is_null()) return std::nullopt;
  return v.get<double>();
}

// A number written only when there is one.
void put_if(json& j, const char* key, const std::optional<double>& v) {
  if (v) j[key] = *v;
}
std::optional<double> number_if(const json& j, const char* key) {
  if (!j.contains(key)) return std::nullopt;
  return number(j, key);
}

}  // namespace

std::vector<std::string> LinearizeResult::parameter_channel_keys() const {
  std::vector<std::string> keys;
  if (summary)
    for (const json& ch : summary->at("parameter_channels"))
      keys.push_back(ch.at("key").get<std::string>());
  return keys;
}

double LinearizeResult::wind_energy_m3ps2() const {
  return summary ? number(summary->at("wind"), "energy_m3ps2") : kNaN;
}

void to_json(json& j, const NominalResult& r) {
  j["status"] = r.status;
  j["reason"] = r.reason;
  j["ok"] = r.ok;
  j["release_s"] = r.release_s;
  j["end_s"] = r.end_s;
  j["final_altitude_m"] = r.final_altitude_m;
  j["min_altitude_after_release_m"] = r.min_altitude_after_release_m;
  j["ground_clearance_m"] = r.ground_clearance_m;
  j["clearance_at_end_m"] = r.clearance_at_end_m;
  j["seconds"] = r.seconds;
}

void from_json(const json& j, NominalResult& r) {
  r.status = j.at("status").get<std::string>();
  r.reason = j.at("reason").get<std::string>();
  r.ok = j.at("ok").get<bool>();
  r.release_s = number(j, "release_s");
  r.end_s = number(j, "end_s");
  r.final_altitude_m = number(j, "final_altitude_m");
  r.min_altitude_after_release_m = number(j, "min_altitude_after_release_m");
  r.ground_clearance_m = number(j, "ground_clearance_m");
  r.clearance_at_end_m = number(j, "clearance_at_end_m");
  r.seconds = number(j, "seconds");
}

void to_json(json& j, const LinearizeResult& r) {
  j["ok"] = r.ok;
  j["reason"] = r.reason;
  if (r.summary) j["summary"] = *r.summary;
  j["order"] = r.order;
  j["nominal_gain"] = r.nominal_gain;
  j["nominal_gain_full"] = r.nominal_gain_full;
  j["disturbance_norm"] = r.disturbance_norm;
  j["horizon_s"] = {r.horizon_s[0], r.horizon_s[1]};
  j["seconds"] = r.seconds;
}

void from_json(const json& j, LinearizeResult& r) {
  r.ok = j.at("ok").get<bool>();
  r.reason = j.at("reason").get<std::string>();
  r.summary = j.contains("summary") ? std::optional<json>(j.at("summary")) : std::nullopt;
  r.order = j.at("order").get<int>();
  r.nominal_gain = number(j, "nominal_gain");
  r.nominal_gain_full = number(j, "nominal_gain_full");
  r.disturbance_norm = number(j, "disturbance_norm");
  const json& h = j.at("horizon_s");
  r.horizon_s = {h.at(0).is_null() ? kNaN : h.at(0).get<double>(),
                 h.at(1).is_null() ? kNaN : h.at(1).get<double>()};
  r.seconds = number(j, "seconds");
}

void to_json(json& j, const BoundRecord& r) {
  j["b"] = r.b;
  j["final_time_s"] = r.final_time_s;
  j["feasible"] = r.feasible;
  j["gamma"] = nullable(r.gamma);
  j["bound_m"] = nullable(r.bound_m);
  j["reason"] = r.reason;
  j["nominal_gamma"] = r.nominal_gamma;
  j["riccati_solves"] = r.riccati_solves;
  j["seconds"] = r.seconds;
  j["theta"] = r.theta ? json(*r.theta) : json(nullptr);
  j["gain_margin_db"] = r.gain_margin_db;
  j["phase_margin_deg"] = r.phase_margin_deg;
  put_if(j, "horizon_s", r.horizon_s);
  j["optimised"] = r.optimised;
}

void from_json(const json& j, BoundRecord& r) {
  r.b = number(j, "b");
  r.final_time_s = number(j, "final_time_s");
  r.feasible = j.at("feasible").get<bool>();
  r.gamma = nullable_number(j, "gamma");
  r.bound_m = nullable_number(j, "bound_m");
  r.reason = j.at("reason").get<std::string>();
  r.nominal_gamma = number(j, "nominal_gamma");
  r.riccati_solves = j.at("riccati_solves").get<long>();
  r.seconds = number(j, "seconds");
  const json& theta = j.at("theta");
  r.theta = theta.is_null() ? std::nullopt
                            : std::optional<std::vector<double>>(theta.get<std::vector<double>>());
  r.gain_margin_db = number(j, "gain_margin_db");
  r.phase_margin_deg = number(j, "phase_margin_deg");
  r.horizon_s = number_if(j, "horizon_s");
  r.optimised = j.at("optimised").get<bool>();
}

void to_json(json& j, const PaperWindScaling& r) {
  j["norm"] = r.norm;
  j["bound_m"] = nullable(r.bound_m);
  j["covered_bound_m"] = nullable(r.covered_bound_m);
}

void from_json(const json& j, PaperWindScaling& r) {
  r.norm = number(j, "norm");
  r.bound_m = nullable_number(j, "bound_m");
  r.covered_bound_m = nullable_number(j, "covered_bound_m");
}

void to_json(json& j, const BoundsResult& r) {
  j["design"] = r.design;
  j["covered_parameters"] = r.covered_parameters;
  j["design_covered"] = r.design_covered;
  j["paper_wind_scaling"] = r.paper_wind_scaling;
  j["sweep"] = r.sweep;
  j["largest_feasible_b"] = nullable(r.largest_feasible_b);
  j["first_infeasible_b"] = nullable(r.first_infeasible_b);
  j["clearance_m"] = r.clearance_m;
  j["impact_b"] = nullable(r.impact_b);
  j["impact_by_infeasibility"] = r.impact_by_infeasibility;
  put_if(j, "impact_gain_margin_db", r.impact_gain_margin_db);
  put_if(j, "impact_phase_margin_deg", r.impact_phase_margin_deg);
  put_if(j, "largest_feasible_gain_margin_db", r.largest_feasible_gain_margin_db);
  put_if(j, "largest_feasible_phase_margin_deg", r.largest_feasible_phase_margin_deg);
  j["seconds"] = r.seconds;
}

void from_json(const json& j, BoundsResult& r) {
  r.design = j.at("design").get<BoundRecord>();
  r.covered_parameters = j.at("covered_parameters").get<std::vector<std::string>>();
  r.design_covered = j.at("design_covered").get<BoundRecord>();
  r.paper_wind_scaling = j.at("paper_wind_scaling").get<PaperWindScaling>();
  r.sweep = j.at("sweep").get<std::vector<BoundRecord>>();
  r.largest_feasible_b = nullable_number(j, "largest_feasible_b");
  r.first_infeasible_b = nullable_number(j, "first_infeasible_b");
  r.clearance_m = number(j, "clearance_m");
  r.impact_b = nullable_number(j, "impact_b");
  r.impact_by_infeasibility = j.at("impact_by_infeasibility").get<bool>();
  r.impact_gain_margin_db = number_if(j, "impact_gain_margin_db");
  r.impact_phase_margin_deg = number_if(j, "impact_phase_margin_deg");
  r.largest_feasible_gain_margin_db = number_if(j, "largest_feasible_gain_margin_db");
  r.largest_feasible_phase_margin_deg = number_if(j, "largest_feasible_phase_margin_deg");
  r.seconds = number(j, "seconds");
}

void to_json(json& j, const TrajectoryTerm& r) {
  j["ok"] = r.ok;
  j["reason"] = r.reason;
  if (!r.ok) return;
  j["runs"] = r.runs;
  j["parameters"] = r.parameters;
  j["max_m"] = r.max_m;
  j["max_nominal_factors_m"] = r.max_nominal_factors_m;
}

void from_json(const json& j, TrajectoryTerm& r) {
  r = TrajectoryTerm();
  r.ok = j.at("ok").get<bool>();
  r.reason = j.at("reason").get<std::string>();
  if (!r.ok) return;
  r.runs = j.at("runs");
  r.parameters = j.at("parameters");
  r.max_m = number(j, "max_m");
  r.max_nominal_factors_m = number(j, "max_nominal_factors_m");
}

void to_json(json& j, const UnresolvedInterval& r) {
  j["from"] = r.from;
  j["to"] = r.to;
  j["difference"] = r.difference;
}

void from_json(const json& j, UnresolvedInterval& r) {
  r.from = number(j, "from");
  r.to = number(j, "to");
  r.difference = number(j, "difference");
}

void to_json(json& j, const CoveredTrajectory& r) {
  j["value"] = r.value;
  j["bounds_m"] = json::array();
  for (const auto& b : r.bounds_m) j["bounds_m"].push_back(nullable(b));
  j["records"] = r.records;
}

void from_json(const json& j, CoveredTrajectory& r) {
  r.value = number(j, "value");
  r.bounds_m.clear();
  for (const json& b : j.at("bounds_m"))
    r.bounds_m.push_back(b.is_null() ? std::nullopt : std::optional<double>(b.get<double>()));
  r.records = j.at("records").get<std::vector<BoundRecord>>();
}

void to_json(json& j, const TrajectoryCover& r) {
  j["key"] = r.key;
  j["dispersed"] = r.dispersed;
  if (!r.dispersed) return;
  j["low"] = r.low;
  j["high"] = r.high;
  j["ok"] = r.ok;
  j["reason"] = r.reason;
  j["term"] = r.term;
  if (!r.ok) return;
  j["trajectories"] = r.trajectories;
  j["grid"] = r.grid;
  j["tolerance"] = r.tolerance;
  j["largest_neighbour_difference"] = r.largest_neighbour_difference;
  j["tolerance_met"] = r.tolerance_met;
  j["unresolved_intervals"] = r.unresolved_intervals;
  j["records"] = r.records;
}

void from_json(const json& j, TrajectoryCover& r) {
  r = TrajectoryCover();
  r.key = j.at("key").get<std::string>();
  r.dispersed = j.at("dispersed").get<bool>();
  if (!r.dispersed) return;
  r.low = number(j, "low");
  r.high = number(j, "high");
  r.ok = j.at("ok").get<bool>();
  r.reason = j.at("reason").get<std::string>();
  r.term = j.at("term").get<TrajectoryTerm>();
  if (!r.ok) return;
  r.trajectories = j.at("trajectories").get<std::vector<CoveredTrajectory>>();
  r.grid.clear();
  for (const json& v : j.at("grid")) r.grid.push_back(v.is_null() ? kNaN : v.get<double>());
  r.tolerance = number(j, "tolerance");
  r.largest_neighbour_difference = number(j, "largest_neighbour_difference");
  r.tolerance_met = j.at("tolerance_met").get<bool>();
  r.unresolved_intervals = j.at("unresolved_intervals").get<std::vector<UnresolvedInterval>>();
  r.records = j.at("records").get<std::vector<BoundRecord>>();
}

void to_json(json& j, const HorizonsResult& r) {
  j["set"] = r.set;
  j["b"] = r.b;
  j["release_s"] = r.release_s;
  j["records"] = r.records;
  if (r.cover) j["cover"] = *r.cover;
  j["seconds"] = r.seconds;
}

void from_json(const json& j, HorizonsResult& r) {
  r.set = j.at("set").get<std::string>();
  r.b = number(j, "b");
  r.release_s = number(j, "release_s");
  r.records = j.at("records").get<std::vector<BoundRecord>>();
  r.cover = j.contains("cover")
                ? std::optional<TrajectoryCover>(j.at("cover").get<TrajectoryCover>())
                : std::nullopt;
  r.seconds = number(j, "seconds");
}

void to_json(json& j, const Replay& r) {
  j["sign"] = r.sign;
  j["status"] = r.status;
  j["reason"] = r.reason;
  j["final_altitude_m"] = r.final_altitude_m;
  j["deviation_m"] = r.deviation_m;
}

void from_json(const json& j, Replay& r) {
  r.sign = number(j, "sign");
  r.status = j.at("status").get<std::string>();
  r.reason = j.at("reason").get<std::string>();
  r.final_altitude_m = number(j, "final_altitude_m");
  r.deviation_m = number(j, "deviation_m");
}

void to_json(json& j, const WorstCaseResult& r) {
  j["b"] = r.b;
  j["feasible"] = r.feasible;
  j["reason"] = r.reason;
  j["bound_m"] = nullable(r.bound_m);
  j["gamma"] = r.gamma;
  j["nominal_gamma"] = r.nominal_gamma;
  j["iqc_seconds"] = r.iqc_seconds;
  if (r.feasible) {
    j["nominal_bound_m"] = r.nominal_bound_m;
    j["replays"] = r.replays;
    j["down"] = r.down;
    j["wind_l2_norm"] = r.wind_l2_norm;
  }
  j["seconds"] = r.seconds;
}

void from_json(const json& j, WorstCaseResult& r) {
  r = WorstCaseResult();
  r.b = number(j, "b");
  r.feasible = j.at("feasible").get<bool>();
  r.reason = j.at("reason").get<std::string>();
  r.bound_m = nullable_number(j, "bound_m");
  r.gamma = number(j, "gamma");
  r.nominal_gamma = number(j, "nominal_gamma");
  r.iqc_seconds = number(j, "iqc_seconds");
  if (r.feasible) {
    r.nominal_bound_m = number(j, "nominal_bound_m");
    r.replays = j.at("replays").get<std::vector<Replay>>();
    r.down = j.at("down").get<Replay>();
    r.wind_l2_norm = number(j, "wind_l2_norm");
  }
  r.seconds = number(j, "seconds");
}

void to_json(json& j, const CampaignSummary& r) { j = r.document; }

void from_json(const json& j, CampaignSummary& r) {
  r.document = j;
  r.runs = j.at("runs").get<long>();
  r.ok = j.at("ok").get<long>();
  r.master_seed = j.at("master_seed").get<std::uint64_t>();
  const json& end = j.at("deviation").at("end");
  r.end_min = end.contains("min") ? number(end, "min") : kNaN;
  r.end_max = end.contains("max") ? number(end, "max") : kNaN;
  r.end_median = end.contains("quantiles") && end.at("quantiles").contains("0.5")
                     ? number(end.at("quantiles"), "0.5")
                     : kNaN;
}

void to_json(json& j, const MonteCarloResult& r) {
  j["exit_code"] = r.exit_code;
  j["ok"] = r.ok;
  j["output"] = r.output;
  if (r.summary) j["summary"] = *r.summary;
  j["seconds"] = r.seconds;
}

void from_json(const json& j, MonteCarloResult& r) {
  r.exit_code = j.at("exit_code").get<int>();
  r.ok = j.at("ok").get<bool>();
  r.output = j.at("output").get<std::string>();
  r.summary = j.contains("summary")
                  ? std::optional<CampaignSummary>(j.at("summary").get<CampaignSummary>())
                  : std::nullopt;
  r.seconds = number(j, "seconds");
}

void to_json(json& j, const ParameterWorst& r) {
  j["key"] = r.key;
  j["low"] = r.low;
  j["high"] = r.high;
  j["worst"] = r.worst;
}

void from_json(const json& j, ParameterWorst& r) {
  r.key = j.at("key").get<std::string>();
  r.low = number(j, "low");
  r.high = number(j, "high");
  r.worst = number(j, "worst");
}

void to_json(json& j, const VariedSearch& r) {
  j["parameters"] = r.parameters;
  j["deviation_m"] = r.deviation_m;
  j["lower_m"] = r.lower_m;
  j["status"] = r.status;
  j["delta"] = r.delta;
  j["kind"] = r.kind;
  j["simulations"] = r.simulations;
  j["seconds"] = r.seconds;
  j["covered_envelope_at_end_m"] = nullable(r.covered_envelope_at_end_m);
  j["covered"] = r.covered;
}

void from_json(const json& j, VariedSearch& r) {
  r.parameters = j.at("parameters").get<std::vector<ParameterWorst>>();
  r.deviation_m = number(j, "deviation_m");
  r.lower_m = number(j, "lower_m");
  r.status = j.at("status").get<std::string>();
  r.delta = j.at("delta").get<std::string>();
  r.kind = j.at("kind").get<std::string>();
  r.simulations = j.at("simulations").get<int>();
  r.seconds = number(j, "seconds");
  r.covered_envelope_at_end_m = nullable_number(j, "covered_envelope_at_end_m");
  r.covered = j.at("covered").get<bool>();
}

SandwichRow SandwichRow::of(json sandwich, std::string search, double mc_worst_m) {
  sandwich["search"] = std::move(search);
  sandwich["mc_worst_m"] = mc_worst_m;
  return sandwich.get<SandwichRow>();
}

void to_json(json& j, const SandwichRow& r) {
  j = r.sandwich;
  j["search"] = r.search;
  j["mc_worst_m"] = r.mc_worst_m;
}

void from_json(const json& j, SandwichRow& r) {
  r.sandwich = j;
  r.sandwich.erase("search");
  r.sandwich.erase("mc_worst_m");
  r.search = j.at("search").get<std::string>();
  r.mc_worst_m = number(j, "mc_worst_m");
  r.b = number(j, "b");
  r.upper_m = nullable_number(j, "upper_m");
  r.linear_lower_m = number(j, "linear_lower_m");
  r.nonlinear_lower_m = nullable_number(j, "nonlinear_lower_m");
  r.nonlinear_status = j.value("nonlinear_status", std::string());
  r.nonlinear_kind = j.value("nonlinear_kind", std::string());
  r.nonlinear_delta = j.value("nonlinear_delta", std::string());
  r.gap = nullable_number(j, "gap");
}

void to_json(json& j, const LowerBoundsResult& r) {
  j["enabled"] = r.enabled;
  if (!r.enabled) return;
  j["varied"] = r.varied;
  j["rows"] = r.rows;
  j["design_replay"] = r.design_replay;
  j["seconds"] = r.seconds;
}

void from_json(const json& j, LowerBoundsResult& r) {
  r = LowerBoundsResult();
  r.enabled = j.at("enabled").get<bool>();
  if (!r.enabled) return;
  r.varied = j.at("varied").get<std::map<std::string, VariedSearch>>();
  r.rows = j.at("rows").get<std::vector<SandwichRow>>();
  r.design_replay = j.at("design_replay").get<std::string>();
  r.seconds = number(j, "seconds");
}

void StudyResults::keep(const std::string& step, const json& result) {
  if (step == kNominalStep) {
    nominal = result.get<NominalResult>();
  } else if (step == kLinearizeStep) {
    linearize = result.get<LinearizeResult>();
  } else if (step == kBoundsStep) {
    bounds = result.get<BoundsResult>();
  } else if (step == kHorizonsStep) {
    horizons = result.get<HorizonsResult>();
  } else if (step == kWorstCaseStep) {
    worst_case = result.get<WorstCaseResult>();
  } else if (step == kMonteCarloStep) {
    montecarlo = result.get<MonteCarloResult>();
  } else if (step == kLowerBoundsStep) {
    lower_bounds = result.get<LowerBoundsResult>();
  } else {
    throw LogicError("internal check failed: no step named " + step);
  }
}

std::optional<double> StudyResults::seconds(const std::string& step) const {
  const auto of = [](const auto& r) {
    return r ? std::optional<double>(r->seconds) : std::nullopt;
  };
  if (step == kNominalStep) return of(nominal);
  if (step == kLinearizeStep) return of(linearize);
  if (step == kBoundsStep) return of(bounds);
  if (step == kHorizonsStep) return of(horizons);
  if (step == kWorstCaseStep) return of(worst_case);
  if (step == kMonteCarloStep) return of(montecarlo);
  if (step == kLowerBoundsStep) return of(lower_bounds);
  throw LogicError("internal check failed: no step named " + step);
}

}  // namespace hale::study
