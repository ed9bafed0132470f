#pragma once
// Exact removal of the states that cannot matter for given inputs and outputs. A state is kept
// only if it is reachable from an input and observable at an output through the sparsity pattern
// of (A, B, C) (union over all models of an LTV grid). Removing the others leaves every
// input-output map unchanged: an unreachable state stays at zero, an unobservable one feeds no
// kept state. In symmetric flight this removes the lateral states from the longitudinal
// analysis (they are decoupled), and the states the loop never reads (for example the altitude
// sensor filter when no law uses altitude).
//
// Finite differences leave round-off (about eps |f| / h) where the exact Jacobian is zero, so
// remove_round_off() first clears plant entries that are negligible against their row.
#include <limits>
#include <string>
#include <vector>

#include "linearize/plant_jacobian.hpp"
#include "linearize/state_space.hpp"

namespace hale::linearize {

inline constexpr double kRoundOffRatio = 1e-7;

struct RoundOffReport {
  int entries_cleared = 0;
  double largest_cleared = 0.0;  // |entry| x its column scale / row scale
  double smallest_kept = std::numeric_limits<double>::infinity();  // the same, of the entries kept
};

// Sets to zero every entry of A, B_u, B_d, C, D whose contribution at the scale of its state or
// input (PlantLinearization::state_magnitude and input_magnitude) is below `ratio` times the
// largest contribution in its row. Measured along the shipped takeoff (9 to 11 m/s): round-off
// reaches 1.2e-8 (the lateral-longitudinal entries of u' and r' at V_to = 10.75 m/s; along a
// takeoff f(x) is not zero and its terms cancel), the smallest physical contributions are 6e-7
// (the modal response to forward speed) and 1e-6 (q' to altitude, the density gradient). The
// default 1e-7 lies between; at 1e-9 the round-off at 10.75 m/s kept the lateral states coupled.
RoundOffReport remove_round_off(PlantLinearization& lin, double ratio = kRoundOffRatio);

// Indices of the states kept (ascending) for the union pattern of `models` (same state order).
std::vector<int> structurally_needed_states(const std::vector<const StateSpace*>& models);

}  // namespace hale::linearize
