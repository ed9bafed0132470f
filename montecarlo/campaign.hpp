#pragma once
// A Monte-Carlo campaign as read from its YAML file (format: docs/campaign-format.md): how many
// runs, the master seed, the data overrides shared by every run, those of the reference (nominal)
// run, the dispersions, and which channel the deviation statistics are taken of.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "common/dispersion.hpp"
#include "common/input_file.hpp"
#include "common/yaml_access.hpp"
#include "montecarlo/run_interface.hpp"

namespace hale::mc {

struct DeviationSettings {
  std::string channel = "altitude_m";  // dev(t) = channel_i(t) - channel_nom(t)
  double bound = 0.0;                  // |dev(t_end)| > bound counts as beyond (channel unit)
  bool has_bound = false;
  double confidence = 0.95;  // of the DKW band and the Clopper-Pearson interval
  std::vector<double> quantile_levels = {0.0, 0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99, 1.0};
};

// A campaign's run count: the samples table and the records grow with it; 1e7 runs of the
// takeoff would take weeks on any machine this toolkit targets.
inline constexpr int kMaxRuns = 10'000'000;

struct Campaign {
  std::string file;  // the campaign file, for messages
  std::string name;
  std::string scenario_file;  // resolved against the campaign file's folder; may be empty
  std::int64_t runs = 0;
  std::uint64_t master_seed = 0;
  Overrides common;     // every run and the reference
  Overrides reference;  // the reference run only, applied after `common` (e.g. wind off)
  std::vector<Dispersion> dispersions;
  DeviationSettings deviation;
  std::string data_identity;  // optional: identifies the data files (part of the fingerprint)
  // The data files the runs read (every document after the overrides and every table, series
  // and structure file they name), as relative_data_files() keeps them against the campaign
  // file's folder: part of the fingerprint, and listed in the journal's header so that a refused
  // resume names the file that changed. Empty for a binding that does not record them.
  std::vector<InputFileRead> data_files;
};

// The scenario file named by a campaign file (resolved), before the data it names are loaded.
std::string scenario_file_of(const std::string& campaign_file);

// Reads and validates a campaign file. `nominal` gives every dispersion key's nominal value (and
// so rejects unknown keys). Errors are InputErrors naming the file, key path, value, expectation.
Campaign load_campaign(const std::string& file, const NominalLookup& nominal);
Campaign parse_campaign(const YAML::Node& root, const std::string& file,
                        const NominalLookup& nominal);

// Hash (FNV-1a, hex) of everything that determines the records: seed, overrides, dispersions,
// deviation channel, data identity and the data files with their digests; not the number of runs
// or the statistics settings, so a campaign can be extended or its summary redone without
// invalidating finished runs.
std::string fingerprint(const Campaign& campaign);

// The folder the campaign's data file paths are relative to: the campaign file's.
std::string campaign_folder(const Campaign& campaign);

// Data files as a campaign or a study keeps them (InputRecorder::files() in, the list out): each
// path relative to `base_dir` (absolute where it has no relative form), sorted by path, each
// (path, digest) once. Relative paths keep the identity when the whole data tree moves (another
// checkout, another node's mount point).
std::vector<InputFileRead> relative_data_files(const std::vector<InputFileRead>& reads,
                                               const std::string& base_dir);

// What differs between the data files recorded when `what` was started and those read now, one
// sentence per file, each naming the file (resolved against base_dir): "PATH changed since WHAT
// was started (digest X, now Y)", "PATH is read now but was not when WHAT was started", "PATH was
// read when WHAT was started but is not now". Empty when the lists agree.
std::vector<std::string> data_file_changes(const std::vector<InputFileRead>& before,
                                           const std::vector<InputFileRead>& now,
                                           const std::string& base_dir, const std::string& what);

// The list as JSON, [{"path": ..., "digest": ...}, ...], and back (InputError naming `file` for
// anything else).
nlohmann::ordered_json data_files_json(const std::vector<InputFileRead>& files);
std::vector<InputFileRead> data_files_from_json(const nlohmann::json& list,
                                                const std::string& file);

}  // namespace hale::mc
