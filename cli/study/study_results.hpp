#pragma once
// The results of the study's steps (study_steps.hpp) as types: what one step passes to the next,
// to the claims and to the report. Each converts to and from the JSON that <step>/step.json and
// study.json ("steps", by step name) keep, key for key: a key present only under a condition is
// written only then, and a value the step has not got (an infeasible bound) is null. Numbers that
// JSON cannot hold (NaN, infinity) are written as null, as nlohmann writes them, and read back as
// NaN. Parts written by a library (hale linearize's summary, the campaign's summary.json, the
// worst-case sandwich) are kept whole as JSON beside the fields the study reads from them.
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hale::study {

// The steps' names: their folders in the study directory and their keys in study.json.
inline constexpr const char* kNominalStep = "1-nominal";
inline constexpr const char* kLinearizeStep = "2-linearize";
inline constexpr const char* kBoundsStep = "3-bounds";
inline constexpr const char* kHorizonsStep = "4-horizons";
inline constexpr const char* kWorstCaseStep = "5-worst-case";
inline constexpr const char* kMonteCarloStep = "6-montecarlo";
inline constexpr const char* kLowerBoundsStep = "7-lower-bounds";

// 1-nominal: the takeoff without wind, uncertainty and sensor noise.
struct NominalResult {
  std::string status;  // sim::to_string of the run
  std::string reason;
  bool ok = false;
  double release_s = 0.0;
  double end_s = 0.0;
  double final_altitude_m = 0.0;
  double min_altitude_after_release_m = 0.0;
  double ground_clearance_m = 0.0;
  double clearance_at_end_m = 0.0;  // height the CG can lose at the end before the airframe touches
  double seconds = 0.0;
};

// 2-linearize: the LTV model and the analysis interconnection (hale linearize).
struct LinearizeResult {
  bool ok = false;
  std::string reason;
  std::optional<nlohmann::json> summary;  // linearize::summary_json, when ok
  int order = 0;                          // of the reduced model (0 when not ok)
  double nominal_gain = 0.0;
  double nominal_gain_full = 0.0;
  double disturbance_norm = 0.0;
  std::array<double, 2> horizon_s{};  // release (t0) and end (tf) of the analysis
  double seconds = 0.0;

  // From the summary (empty, NaN without one): the keys of the parameter channels (the derivative
  // factors of the covered bound) and the energy of the campaign's most energetic gust (Eq. 17).
  [[nodiscard]] std::vector<std::string> parameter_channel_keys() const;
  [[nodiscard]] double wind_energy_m3ps2() const;
};

// One robust bound: b, the final time and what the IQC analysis found.
struct BoundRecord {
  double b = 0.0;
  double final_time_s = 0.0;
  bool feasible = false;
  std::optional<double> gamma;    // null when infeasible, and in the cover's largest bounds
  std::optional<double> bound_m;  // null when infeasible
  std::string reason;
  double nominal_gamma = 0.0;
  long riccati_solves = 0;
  double seconds = 0.0;
  std::optional<std::vector<double>>
      theta;  // the multiplier, to seed neighbours; null if infeasible
  double gain_margin_db = 0.0;
  double phase_margin_deg = 0.0;
  std::optional<double> horizon_s;  // T after release, in the bounds over horizons only
  // false: the bound of a neighbouring problem's multiplier (theta), verified but not optimised
  // (the envelope's grid trajectories where they do not decide the envelope).
  bool optimised = true;
};

// The design bound with the paper's wind scaling: gamma times the Eq. 17 energy.
struct PaperWindScaling {
  double norm = 0.0;
  std::optional<double> bound_m;          // null when the design bound is infeasible
  std::optional<double> covered_bound_m;  // null when the covered design bound is infeasible
};

// 3-bounds: the bound at the design b and the sweep over b (Fig. 7).
struct BoundsResult {
  BoundRecord design;                           // the paper's set (the disk)
  std::vector<std::string> covered_parameters;  // keys of the derivative factors covered
  BoundRecord design_covered;  // the disk and the derivative factors (= design without factors)
  PaperWindScaling paper_wind_scaling;
  std::vector<BoundRecord> sweep;  // in increasing b
  std::optional<double> largest_feasible_b;
  std::optional<double> first_infeasible_b;  // null when the sweep found no edge
  double clearance_m = 0.0;
  std::optional<double> impact_b;  // the first b whose bound exceeds the clearance (or none)
  bool impact_by_infeasibility = false;
  // Absent without impact_b, without largest_feasible_b:
  std::optional<double> impact_gain_margin_db;
  std::optional<double> impact_phase_margin_deg;
  std::optional<double> largest_feasible_gain_margin_db;
  std::optional<double> largest_feasible_phase_margin_deg;
  double seconds = 0.0;
};

// The trajectory term of the envelope's cover (the nonlinear runs across the covered range).
struct TrajectoryTerm {
  bool ok = false;
  std::string reason;
  // When ok:
  nlohmann::json runs;        // case, status, reason of every run (only written)
  nlohmann::json parameters;  // key, low, high of the covered derivative factors (only written)
  double max_m = 0.0;
  double max_nominal_factors_m = 0.0;
};

struct UnresolvedInterval {
  double from = 0.0;
  double to = 0.0;
  double difference = 0.0;  // relative, of the neighbours' bounds
};

// The bounds over the horizons about the trajectory at one value of the covered key.
struct CoveredTrajectory {
  double value = 0.0;
  std::vector<std::optional<double>> bounds_m;  // of the records, null where infeasible
  std::vector<BoundRecord> records;
};

// The envelope's cover of the dispersed trajectory value (StudyConfig::trajectory_cover).
struct TrajectoryCover {
  std::string key;
  bool dispersed = false;  // whether the campaign disperses key; nothing below when not
  double low = 0.0;
  double high = 0.0;
  bool ok = false;
  std::string reason;
  TrajectoryTerm term;
  // When ok:
  std::vector<CoveredTrajectory> trajectories;
  std::vector<double> grid;
  double tolerance = 0.0;
  double largest_neighbour_difference = 0.0;
  bool tolerance_met = false;
  std::vector<UnresolvedInterval> unresolved_intervals;
  std::vector<BoundRecord> records;  // the largest bound of each horizon over the grid
};

// 4-horizons: the bounds over final times after release (the envelope, Fig. 9b).
struct HorizonsResult {
  std::string set;  // "covered" or "disk"
  double b = 0.0;
  double release_s = 0.0;
  std::vector<BoundRecord> records;      // with horizon_s
  std::optional<TrajectoryCover> cover;  // absent when the study covers no trajectory value
  double seconds = 0.0;
};

// The worst-case wind replayed with one sign.
struct Replay {
  double sign = 1.0;
  std::string status;
  std::string reason;
  double final_altitude_m = 0.0;
  double deviation_m = 0.0;
};

// 5-worst-case: the worst-case wind at a small b replayed in the nonlinear simulation (Fig. 8).
struct WorstCaseResult {
  double b = 0.0;
  bool feasible = false;
  std::string reason;
  std::optional<double> bound_m;  // null when infeasible
  double gamma = 0.0;
  double nominal_gamma = 0.0;
  double iqc_seconds = 0.0;
  // When feasible:
  double nominal_bound_m = 0.0;
  std::vector<Replay> replays;  // plus, minus
  Replay down;                  // the replay that goes down further
  double wind_l2_norm = 0.0;
  double seconds = 0.0;
};

// The campaign's summary.json (montecarlo/summary.cpp) and the fields the study reads from it.
struct CampaignSummary {
  nlohmann::json document;  // as the campaign wrote it, kept whole
  long runs = 0;
  long ok = 0;
  std::uint64_t master_seed = 0;
  // dh(t_end): NaN without a finished run; the median NaN unless 0.5 is a quantile level.
  double end_min = 0.0;
  double end_max = 0.0;
  double end_median = 0.0;
};

// 6-montecarlo: the campaign (hale mc).
struct MonteCarloResult {
  int exit_code = 0;
  bool ok = false;
  std::string output;                      // what hale mc printed
  std::optional<CampaignSummary> summary;  // when ok
  double seconds = 0.0;
};

struct ParameterWorst {
  std::string key;
  double low = 0.0;
  double high = 0.0;
  double worst = 0.0;
};

// A search at the design b that varies campaign parameters as well.
struct VariedSearch {
  std::vector<ParameterWorst> parameters;
  double deviation_m = 0.0;
  double lower_m = 0.0;
  std::string status;
  std::string delta;
  std::string kind;
  int simulations = 0;
  double seconds = 0.0;
  std::optional<double> covered_envelope_at_end_m;  // null without a covering envelope
  bool covered = false;  // whether that envelope covers this search's set
};

// One row of the lower-bound table: worstcase::to_json of a sandwich, the search and the campaign's
// worst, with the fields the study reads from it.
struct SandwichRow {
  nlohmann::json sandwich;  // worstcase::to_json, kept whole
  std::string search;
  double mc_worst_m = 0.0;  // NaN without a campaign
  // From the sandwich:
  double b = 0.0;
  std::optional<double> upper_m;  // null when the IQC bound is infeasible
  double linear_lower_m = 0.0;
  std::optional<double> nonlinear_lower_m;  // null without a nonlinear search
  std::string nonlinear_status;             // these three empty without one
  std::string nonlinear_kind;
  std::string nonlinear_delta;
  std::optional<double> gap;

  // The row of a sandwich's JSON.
  static SandwichRow of(nlohmann::json sandwich, std::string search, double mc_worst_m);
};

// 7-lower-bounds: the worst-case search beside the bounds (Fig. 7). Only `enabled` when off.
struct LowerBoundsResult {
  bool enabled = false;
  std::map<std::string, VariedSearch> varied;  // covered_dispersion, all_parameters
  std::vector<SandwichRow> rows;               // in increasing b
  std::string design_replay;                   // the command that replays the design b's worst
  double seconds = 0.0;
};

void to_json(nlohmann::json& j, const NominalResult& r);
void from_json(const nlohmann::json& j, NominalResult& r);
void to_json(nlohmann::json& j, const LinearizeResult& r);
void from_json(const nlohmann::json& j, LinearizeResult& r);
void to_json(nlohmann::json& j, const BoundRecord& r);
void from_json(const nlohmann::json& j, BoundRecord& r);
void to_json(nlohmann::json& j, const PaperWindScaling& r);
void from_json(const nlohmann::json& j, PaperWindScaling& r);
void to_json(nlohmann::json& j, const BoundsResult& r);
void from_json(const nlohmann::json& j, BoundsResult& r);
void to_json(nlohmann::json& j, const TrajectoryTerm& r);
void from_json(const nlohmann::json& j, TrajectoryTerm& r);
void to_json(nlohmann::json& j, const UnresolvedInterval& r);
void from_json(const nlohmann::json& j, UnresolvedInterval& r);
void to_json(nlohmann::json& j, const CoveredTrajectory& r);
void from_json(const nlohmann::json& j, CoveredTrajectory& r);
void to_json(nlohmann::json& j, const TrajectoryCover& r);
void from_json(const nlohmann::json& j, TrajectoryCover& r);
void to_json(nlohmann::json& j, const HorizonsResult& r);
void from_json(const nlohmann::json& j, HorizonsResult& r);
void to_json(nlohmann::json& j, const Replay& r);
void from_json(const nlohmann::json& j, Replay& r);
void to_json(nlohmann::json& j, const WorstCaseResult& r);
void from_json(const nlohmann::json& j, WorstCaseResult& r);
void to_json(nlohmann::json& j, const CampaignSummary& r);
void from_json(const nlohmann::json& j, CampaignSummary& r);
void to_json(nlohmann::json& j, const MonteCarloResult& r);
void from_json(const nlohmann::json& j, MonteCarloResult& r);
void to_json(nlohmann::json& j, const ParameterWorst& r);
void from_json(const nlohmann::json& j, ParameterWorst& r);
void to_json(nlohmann::json& j, const VariedSearch& r);
void from_json(const nlohmann::json& j, VariedSearch& r);
void to_json(nlohmann::json& j, const SandwichRow& r);
void from_json(const nlohmann::json& j, SandwichRow& r);
void to_json(nlohmann::json& j, const LowerBoundsResult& r);
void from_json(const nlohmann::json& j, LowerBoundsResult& r);

// The results of the finished steps (those of a study stopped or interrupted are missing).
struct StudyResults {
  std::optional<NominalResult> nominal;
  std::optional<LinearizeResult> linearize;
  std::optional<BoundsResult> bounds;
  std::optional<HorizonsResult> horizons;
  std::optional<WorstCaseResult> worst_case;
  std::optional<MonteCarloResult> montecarlo;
  std::optional<LowerBoundsResult> lower_bounds;

  // Keeps the result of the step named `step` from its JSON (step.json's "result"); throws
  // nlohmann::json::exception when the JSON is not such a result.
  void keep(const std::string& step, const nlohmann::json& result);
  // The seconds the step took (0 for lower bounds that are off), or nullopt when it has no result.
  [[nodiscard]] std::optional<double> seconds(const std::string& step) const;
};

}  // namespace hale::study
