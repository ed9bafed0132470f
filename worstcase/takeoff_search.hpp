#pragma once
// The worst-case search in the closed-loop nonlinear simulation of a takeoff: the largest altitude
// deviation at T (or the largest ratio |dh(t)| / envelope(t)) over the set an IQC bound covers and
// the campaign samples: winds of L2[t0, T] norm <= the disturbance norm (piecewise linear on a
// node grid, uniform over the aircraft along the analysis's wind direction; and the campaign's
// 1-cos family at its energy, any gradient, start and sign), the elevator disk Delta of norm <= b
// (static or first-order all-pass, sim/elevator_disk.hpp) and the campaign's parameters in their
// ranges. Every value found is a real trajectory: a lower bound of the true worst case.
//
// The steps (docs/worstcase.md): the warm starts (the IQC and the linear worst winds, both signs,
// with the linear search's worst Deltas) -> sphere ascent of the wind -> compass search of Delta
// and the parameters -> sphere ascent again -> the 1-cos family on a grid of gradient, start and
// sign, refined by compass. Deterministic for any thread count (worstcase/ascent.hpp).
#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "common/yaml_access.hpp"
#include "iqc/gramian.hpp"
#include "sim/simulation.hpp"
#include "worstcase/disk_delta.hpp"

namespace hale::worstcase {

// A data value the search varies within [lo, hi] (its nominal inside), e.g.
// aircraft.uncertainty.cm_alpha_factor or scenario.initial.veas_mps.
struct ParameterRange {
  std::string key;
  double nominal = 0.0;
  double lo = 0.0;
  double hi = 0.0;
};

enum class SearchObjective { kFinalDeviation, kEnvelopeRatio };

struct TakeoffSearchSettings {
  std::string scenario_file;
  Overrides model_overrides;  // scenario.|aircraft.|fcs. values of every run
  double b = 0.0;             // disk bound, < 1
  double disturbance_norm = 0.0;
  Eigen::Vector3d wind_direction_e = Eigen::Vector3d::UnitZ();  // d > 0 blows along it
  double t0_s = 0.0;                                            // horizon of the wind (release)
  double tf_s = 0.0;                                            // T, the scenario's end
  std::vector<ParameterRange> parameters;  // empty: the nominal aircraft and airspeed
  int nodes = 41;
  // The 1-cos family (gradients in [gradient_min_m, gradient_max_m], any start in [t0, T)).
  // The gust's energy is the smaller of gust_energy_m3ps2 and the energy whose time-domain norm at
  // the lowest take-off airspeed searched is the disturbance norm (models::gust_l2_norm), so that
  // every gust lies inside the L2 ball.
  bool one_minus_cosine = true;
  double gust_energy_m3ps2 = 1.2;
  double gradient_min_m = 5.0;
  double gradient_max_m = 35.0;
  std::vector<iqc::Signal> warm_winds;  // m/s along wind_direction_e, e.g. the IQC worst case
  std::vector<DiskDelta> warm_deltas;   // e.g. the linear search's worst (empty: Delta = 0)
  SearchObjective objective = SearchObjective::kFinalDeviation;
  std::vector<double> envelope_times_s, envelope_m;  // kEnvelopeRatio: linear in t
  int ascent_iterations = 4;
  int rounds = 2;     // (wind ascent, compass of Delta and parameters) repetitions
  int gust_grid = 7;  // gradients and starts of the 1-cos grid, each
  int threads = 0;
};

struct Realisation {
  bool gust = false;     // true: a 1-cos gust, false: a wind series
  Eigen::VectorXd wind;  // series: node values (m/s along wind_direction_e)
  std::vector<double> node_times_s;
  double gradient_m = 0.0;    // gust
  double energy_m3ps2 = 0.0;  // gust: E_g, inside the L2 ball at the lowest airspeed flown
  double start_s = 0.0;
  double sign = 1.0;
  DiskDelta delta;
  std::vector<double> parameters;  // one per TakeoffSearchSettings::parameters
};

struct Evaluation {
  double objective = 0.0;         // what the search maximises (sign * dh(T), or the envelope ratio)
  double deviation_m = 0.0;       // dh(T) = h(T) - h_nom(T) (at the end of a run that ended early)
  double final_altitude_m = 0.0;  // h at the run's last sample
  double peak_ratio = 0.0;        // largest |dh(t)| / envelope(t) (kEnvelopeRatio)
  double peak_time_s = 0.0;
  std::string status = "ok";  // sim::to_string of the run
  std::string reason;
};

struct SearchCandidate {
  Realisation realisation;
  Evaluation evaluation;
};

struct TakeoffSearchResult {
  SearchCandidate best;  // the largest of series and gust
  SearchCandidate best_series;
  std::optional<SearchCandidate> best_gust;
  double nominal_final_altitude_m = 0.0;
  double gust_energy_m3ps2 = 0.0;  // of the 1-cos family flown
  double wind_l2_norm = 0.0;       // of the best series (= the disturbance norm)
  int simulations = 0;             // every nonlinear run, references included
  double seconds = 0.0;
  std::vector<std::string> log;  // one line per step
};

TakeoffSearchResult search_takeoff(const TakeoffSearchSettings& settings);

// The realisation as files `hale sim` replays bit for bit: scenario.yaml (the scenario with every
// scenario value of the search, the wind and the elevator disk in it; the aircraft and laws by
// absolute path), wind.csv for a series, and realisation.json (the value, the Delta, the
// parameters and the replay command, whose --set carry the aircraft values).
void write_realisation(const TakeoffSearchSettings& settings, const TakeoffSearchResult& result,
                       const SearchCandidate& candidate, const std::string& dir);

// The command line that replays a realisation written to `dir`.
std::string replay_command(const TakeoffSearchSettings& settings, const Realisation& r,
                           const std::string& dir);

// Shortest text that reads back to the same double.
std::string exact_text(double v);

}  // namespace hale::worstcase
