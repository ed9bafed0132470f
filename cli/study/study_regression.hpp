#pragma once
// Regression of a whole study against a baseline study, for control-law regression in a team's CI
// (`hale regress --baseline STUDY_DIR --run STUDY_DIR`): the guarantees (design bound, largest
// feasible and impact b, the envelope's bounds over horizons), the Monte-Carlo statistics
// (dh(t_end) quantiles, largest |dh|, failures, runs beyond the bound) and the claims. Each
// quantity has a direction: a bound that grows or a b that shrinks is worse; quantiles of the
// signed dh(t_end) have none, any change beyond the tolerance is reported.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace hale::study {

// Defaults at the resolution of the numbers compared, so that any change of the law shows: the
// IQC bounds are converged to about 1e-4 relative (docs/iqc.md), the margin sweep to its
// resolution (0.01), and the Monte-Carlo statistics are deterministic (bit-identical for any
// thread count), so only a few millimetres are allowed for platform differences.
struct StudyTolerances {
  double bound_relative = 1e-3;       // IQC bounds (m): |run - base| <= bound_relative * |base|
  double b_absolute = 0.01;           // largest feasible b, impact b
  double deviation_m = 0.002;         // Monte-Carlo quantiles and extremes of dh (m) ...
  double deviation_relative = 0.005;  // ... or this fraction of |base|, whichever is larger
  int failures = 0;         // more failed (or beyond-bound) runs than the baseline plus this fail
  bool worse_only = false;  // only a change for the worse fails (a signed one: growing magnitude)
};

// `file`: YAML with the keys above under `study:` (bound_relative, b_absolute, deviation_m,
// deviation_relative, failures, worse_only); unknown keys are an InputError.
StudyTolerances load_study_tolerances(const std::string& file);

enum class Direction { kHigherIsWorse, kLowerIsWorse, kNone };

struct StudyComparison {
  std::string quantity;  // e.g. "bound at b = 0.51 (m)"
  double baseline = 0.0;
  double run = 0.0;
  double allowed = 0.0;  // largest |run - baseline| that passes
  Direction direction = Direction::kNone;
  bool passed = true;
  std::string verdict;  // "ok", "worse", "better", "changed", "claim lost", ...
};

// A finished study as written by hale study: dir/study.json and dir/claims.json.
struct StudyDocument {
  std::string dir;
  nlohmann::json study;
  nlohmann::json claims;
};

// Reads a study folder; a missing or unfinished study is an InputError.
StudyDocument load_study_document(const std::string& dir);

// Compares a study with its baseline. Quantities present in only one of them (another sweep,
// other horizons) are an InputError naming the quantity: the studies are not comparable.
std::vector<StudyComparison> compare_studies(const StudyDocument& baseline,
                                             const StudyDocument& run,
                                             const StudyTolerances& tolerances);

// True if `dir` holds a study (study.json).
bool is_study_dir(const std::string& dir);

}  // namespace hale::study
