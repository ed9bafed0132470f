#pragma once
// What a Monte-Carlo campaign file tells the linear analysis about the set it must cover: the
// range of values each dispersion can give (the wind scaling's gust energy and lowest airspeed,
// the derivative factors' parameter channels). Each entry of the campaign's `dispersions` list is
// read by the campaign's own reader (common/dispersion.hpp, docs/campaign-format.md).
#include <string>
#include <utility>
#include <vector>

#include "common/yaml_access.hpp"
#include "linearize/analysis_loop.hpp"
#include "models/aircraft.hpp"

namespace hale::linearize {

// [lowest, highest] value of one entry of `dispersions` about the nominal value of its key. An
// unbounded distribution (normal) is an InputError naming the key, saying `purpose`.
std::pair<double, double> dispersion_range(const YamlMap& dispersion, double nominal,
                                           const std::string& purpose);

// The aircraft's value of a derivative factor.
double factor_value(const models::UncertaintyFactors& factors, DerivativeFactor factor);

// A derivative factor the analysis covers as a parameter channel and the range of its values.
struct ParameterRange {
  DerivativeFactor factor = DerivativeFactor::kCmAlpha;
  double low = 1.0;
  double high = 1.0;
};

// Every aircraft.uncertainty.*_factor the campaign disperses, in the campaign's order, about the
// aircraft's own factors (the linearised scenario's). A factor the parameter channels cannot carry
// (profile drag, stiffness, damping, actuator bandwidth), one dispersed from an unbounded
// distribution, or one the campaign's `set` changes for every run (the analysis would not be made
// about its reference run) is an InputError naming the key.
std::vector<ParameterRange> campaign_parameter_ranges(
    const std::string& campaign_file, const models::UncertaintyFactors& aircraft_factors);

}  // namespace hale::linearize
