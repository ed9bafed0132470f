#pragma once
// Loading an analysis problem: the YAML problem file (docs/iqc-problem-format.md) and the
// MATLAB v5 system file it names. Every error names the file, the key path, the value and what
// was expected; dimension mismatches and non-finite entries are caught here, before analysis.
#include <string>

#include "common/yaml_access.hpp"
#include "iqc/analysis.hpp"

namespace hale::iqc {

// Limits of the input (docs/iqc-problem-format.md states each with its key). Beyond them a value
// describes nothing this engine can analyse in bounded time and memory, or it overflows the
// Riccati setup (an A scaled by 1e300 crashed it), so it is bad input rather than a long run.
// |entry| of A, B, C and D: the limit of every number of the YAML documents too.
inline constexpr double kMaxSystemEntry = kMaxInputMagnitude;
inline constexpr double kMaxTimeS = 1e9;             // |t| of the grid and of the horizon, s
inline constexpr double kMaxHorizonLengthS = 1e6;    // T - t0, s
inline constexpr int kMaxStates = 200;               // states of the plant and with the filters
inline constexpr int kMaxChannels = 1000;            // inputs [w; d], outputs [v; e] of the plant
inline constexpr double kMaxUncertaintyBound = 1e6;  // b of dynamic_lti and static_real
inline constexpr double kMaxSectorSlope = 1e6;       // |alpha|, |beta| of a sector block
inline constexpr double kMinBasisPole = -1e4;        // rho of the basis, rad/s
inline constexpr double kMaxBasisPole = -1e-4;
inline constexpr int kMaxWorstCaseSamples = 100000;  // worst_case.samples
inline constexpr int kMaxDecisionVariables = 1000;   // multiplier variables of all blocks
inline constexpr int kMaxPopulation = 20000;         // NP_init of L-SHADE
inline constexpr int kMaxThreadsOption = 1024;       // optimizer.threads, --threads

// An uncertainty bound b (||Delta|| <= b) from `what` (--bound, --sweep-bound): an InputError
// unless 0 <= b <= kMaxUncertaintyBound, the range of the problem file's `bound`.
void check_uncertainty_bound(double b, const std::string& what);

// A --threads value: an InputError unless 1 <= k <= kMaxThreadsOption.
void check_threads_option(int threads, const std::string& what);

// Reads t, A, B, C, D (and the optional input_names, output_names, state_names) from a .mat file.
LtvSystem read_system_file(const std::string& path);

// Writes a system in the same format (2-D matrices for an LTI system).
void write_system_file(const std::string& path, const LtvSystem& system);

struct LoadedProblem {
  AnalysisProblem problem;
  std::string problem_file;
  std::string system_file;
};

// Loads and validates a problem; overrides ("key.path=value") are applied to the YAML first.
LoadedProblem load_problem(const std::string& path, const Overrides& overrides = {});

// Checks that the system grid covers the horizon and that the Euclidean metric has no
// feedthrough to e at T; throws InputError naming `file`.
void validate_horizon(const AnalysisProblem& problem, const std::string& file);

}  // namespace hale::iqc
