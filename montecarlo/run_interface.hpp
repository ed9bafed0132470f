#pragma once
// The one interface between the campaign engine and whatever it runs: the engine samples the
// dispersions, hands each case to a RunFunction and records what comes back. It knows nothing of
// aircraft; the `hale mc` verb binds a closed-loop takeoff to it. Any scenario and any channel
// works.
//
// Contract of a RunFunction:
//  - it is called concurrently from several threads (and processes), so it may read shared
//    immutable data (the loaded model) but keeps everything that changes in locals of the call;
//  - it is a pure function of its RunCase: same case, bit-identical result, whatever the thread;
//  - its randomness comes only from the seeds in the case (sensor noise, turbulence);
//  - a numerical failure is returned as a status with a reason, not thrown; an exception is
//    recorded as status `error` with its message and does not stop the campaign, except
//    hale::InputError (bad data, the same for every run), which does stop it;
//  - it may poll case.stop_requested() in long loops and return RunStatus::kInterrupted, which is
//    never recorded (the run is repeated on --resume).
//  - every run of a campaign reports its channels on the same time grid as the reference run
//    (the nominal case); the engine forms the deviations channel(t) - channel_nom(t) from them.
//
// Example (a binding in cli/cmd_mc.cpp; `Takeoff` and `simulate` stand for the simulator's API):
//
//   hale::mc::RunFunction run = [&model](const hale::mc::RunCase& c) {
//     Takeoff takeoff(model, c.overrides);              // per-run state, shared const model
//     takeoff.set_noise_seed(c.sensor_noise_seed);
//     takeoff.set_turbulence_seed(c.turbulence_seed);
//     const auto out = simulate(takeoff, [&] { return c.stop_requested(); });
//     hale::mc::RunResult r;
//     r.status = out.ground_contact ? hale::mc::RunStatus::kGroundContact :
//     hale::mc::RunStatus::kOk; r.reason = out.message; r.metrics =
//     {{"min_altitude_after_release_m", out.min_h_m}, {"gust_amplitude_mps", out.u_ds}}; r.time_s =
//     out.time_s; r.channels = {{"altitude_m", out.altitude_m}}; return r;
//   };
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/yaml_access.hpp"

namespace hale::mc {

// Outcome of one run. Everything but kOk counts as a failure by status in the summary.
enum class RunStatus {
  kOk,
  kGroundContact,  // the aircraft touched the ground after release
  kDiverged,       // non-finite or runaway state
  kSolverError,    // the integrator failed (step size, convergence)
  kTrimFailed,     // no initial equilibrium for the sampled data
  kInvalidResult,  // the result broke the contract above (grid, non-finite metric)
  kError,          // the run function threw
  kInterrupted,    // abandoned on a stop request; never recorded
};

std::string_view to_string(RunStatus status);
// Inverse of to_string; false if the word is unknown.
bool parse_status(std::string_view word, RunStatus& status);

// One case to run: what differs from the nominal data, and the run's own random seeds.
struct RunCase {
  std::int64_t index = 0;  // run index 0..runs-1; -1 for the reference (nominal) run
  // Data overrides by dotted path with the document prefix ("aircraft.", "fcs.", "scenario."):
  // the campaign's common overrides, then the reference or the sampled ones, in that order.
  Overrides overrides;
  std::uint64_t sensor_noise_seed = 0;  // derive_seed(master, index, kSensorNoise)
  std::uint64_t turbulence_seed = 0;    // derive_seed(master, index, kTurbulence)
  const std::atomic<bool>* stop = nullptr;

  [[nodiscard]] bool stop_requested() const {
    return stop != nullptr && stop->load(std::memory_order_relaxed);
  }
};

// What a run reports: status, named scalars, and channel histories on a common time grid.
struct RunResult {
  RunStatus status = RunStatus::kOk;
  std::string reason;                                   // why it failed; empty for kOk
  std::map<std::string, double> metrics;                // names carry units: "peak_alpha_rad"
  std::vector<double> time_s;                           // common time grid of every channel
  std::map<std::string, std::vector<double>> channels;  // name -> values on time_s
};

using RunFunction = std::function<RunResult(const RunCase&)>;

}  // namespace hale::mc
