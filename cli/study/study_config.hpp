#pragma once
// The study file (data/studies/takeoff.yaml, docs/study.md): which scenario and campaign, the
// linearisation, the IQC bounds and sweeps, the Monte-Carlo size, the claims' tolerance and the
// reference paper's numbers for the report.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "common/input_file.hpp"
#include "common/yaml_access.hpp"

namespace hale::study {

struct BoundSweep {
  double start = 0.001;
  double step = 0.1;
  double stop = 0.99;
  double resolution = 0.01;
};

struct StudyConfig {
  std::string file;
  std::string text;  // the file as read, with the overrides applied (joins the fingerprint)
  std::string name;
  std::string scenario_file;
  std::string campaign_file;
  int order = 12;
  std::string reduction = "groups";  // linearize::reduction_method_name
  double grid_s = 0.05;
  int threads = 0;
  double design_bound = 0.51;
  BoundSweep sweep;
  std::vector<double> horizons_s;
  double horizon_bound = 0.51;
  // A value the campaign disperses that changes the trajectory itself (the take-off airspeed),
  // which the analysis about the nominal trajectory does not cover: the envelope adds the bounds
  // about the trajectories at the ends of its range and the nonlinear trajectory difference
  // (docs/study.md, The envelope and the trajectory dispersion). Empty: the nominal envelope only.
  std::string trajectory_cover = "scenario.initial.veas_mps";
  int trajectory_samples = 21;  // nonlinear runs across the range for the trajectory term
  // The grid of the covered value is refined (midpoints) until the bounds about neighbouring
  // trajectories differ by less than this, relative, at every horizon; at most grid_points.
  double trajectory_tolerance = 0.02;
  int trajectory_grid_points = 17;
  // The derivative factors the campaign disperses as static real blocks of the covered bound
  // (docs/study.md, What each bound covers); false: the disk-only bound everywhere.
  bool parameter_cover = true;
  double replay_bound = 0.001;
  // The lower bounds (docs/worstcase.md): the worst-case search at the design b (wind and Delta
  // at the nominal trajectory; with the covered dispersion; with every campaign parameter) and at
  // `lower_other_bounds` further feasible b of the sweep (wind and Delta).
  bool lower_bounds = true;
  int lower_other_bounds = 4;
  int lower_nodes = 41;
  int lower_iterations = 4;
  int lower_gust_grid = 7;  // gradients and starts of the 1-cos grid, each
  std::optional<long> runs;
  double replay_tolerance = 0.15;
  nlohmann::json paper;  // name -> number or text, for the report
  // Overrides of the aircraft, the laws or the scenario (paths starting with aircraft., fcs. or
  // scenario.), applied in every step: the nominal run, the linearisation, the replay and every
  // Monte-Carlo run. For checking a changed law: --set fcs.pitch.k_theta=1.2.
  Overrides model_overrides;
  // Every data file the study's results depend on, with its digest, path relative to the study
  // file's folder (mc::relative_data_files): the study file, the campaign file, and every file
  // the scenario and the campaign's runs read with the model overrides. Joins the fingerprint and
  // is kept in study.json, so that a refused --resume names the file that changed.
  std::vector<InputFileRead> data_files;
};

// Reads and validates the file; `overrides` replace values by path ("monte_carlo.runs=40"); those
// of the aircraft, laws or scenario become model_overrides. Loads the scenario and the campaign
// once, as the steps will, to record data_files (so bad data is reported before any step).
StudyConfig load_study_config(const std::string& path, const Overrides& overrides = {});

}  // namespace hale::study
