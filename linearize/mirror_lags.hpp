#pragma once
// The unsteady strips' lag states in mirror coordinates. For every pair of strips that mirror
// each other across the aircraft's plane of symmetry (same surface, y -> -y, same chord), the
// lags x_l and x_r of each fit become their symmetric part s = (x_l + x_r) / 2 and their
// antisymmetric part a = (x_l - x_r) / 2 (x_l = s + a, x_r = s - a). In symmetric flight the
// longitudinal motion drives only s and the lateral motion only a, and s produces no rolling or
// yawing moment and no force on an antisymmetric mode. In strip coordinates every lag ties both
// (the left and right lags' effects cancel only numerically), so the structural pruning could not
// remove the lateral states and antisymmetric modes of an unsteady model from a longitudinal
// analysis; in mirror coordinates it removes them as it does for the quasi-steady model. A state
// transformation: every input-output map is unchanged.
#include <string>
#include <vector>

#include "linearize/plant_jacobian.hpp"
#include "models/aircraft.hpp"
#include "sim/state_layout.hpp"

namespace hale::linearize {

struct MirrorPair {
  int left = 0;   // state index: becomes the symmetric part
  int right = 0;  // state index: becomes the antisymmetric part
};

struct MirrorLags {
  std::vector<MirrorPair> pairs;
  // Names of the new states ("wingsym_strip03_wagner_lag_1_mps", "winganti_strip03_...", the
  // number counting the surface's pairs in strip order), so that the reduction groups them by
  // surface, symmetry and lag.
  std::vector<std::string> symmetric_names, antisymmetric_names;
};

// The mirror pairs of the aircraft's strip lags in `layout` (none for the quasi-steady model; a
// strip without a mirror image, as on a fin in the plane of symmetry, keeps its lags).
MirrorLags mirror_lags(const models::Aircraft& aircraft, const sim::StateLayout& layout);

// The plant in mirror coordinates z (x = T z): A <- T^-1 A T, B <- T^-1 B, C <- C T, and the
// operating point, its derivative, the state names and the state magnitudes (the larger of the
// pair's) to match. Made before remove_round_off, which then clears what cancels.
void to_mirror_coordinates(PlantLinearization& lin, const MirrorLags& lags);

}  // namespace hale::linearize
