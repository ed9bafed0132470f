#pragma once
// A dispersion: how one data value varies over a campaign. The distribution's parameters are given
// either as values (absolute), as offsets added to the nominal, or as fractions of the nominal
// (relative: value = nominal * (1 + x)). See docs/campaign-format.md. Read here once for the
// campaign that samples it (montecarlo/) and for the analyses that must cover its range
// (linearize/, the study).
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/random.hpp"
#include "common/yaml_access.hpp"

namespace hale {

// Value of a data path ("aircraft.uncertainty.cm_q_factor") in the nominal data: checks that a
// dispersion's key exists and gives the nominal for relative dispersions and bound checks. Throws
// hale::InputError for an unknown path or a non-numeric value.
using NominalLookup = std::function<double(const std::string& path)>;

enum class Distribution { kUniform, kNormal, kTruncatedNormal, kFixed, kDiscrete };
enum class Reference { kAbsolute, kOffset, kRelative };

struct Dispersion {
  std::string key;  // data path with document prefix
  Distribution distribution = Distribution::kFixed;
  Reference reference = Reference::kAbsolute;
  double nominal = 0.0;  // from the data files, through the NominalLookup
  // Parameters in the units of `reference` (values, offsets or fractions).
  double min = 0.0;  // uniform, truncated_normal
  double max = 0.0;
  double mean = 0.0;            // normal, truncated_normal
  double sigma = 0.0;           // normal, truncated_normal
  double value = 0.0;           // fixed
  std::vector<double> values;   // discrete
  std::vector<double> weights;  // discrete, normalised to sum 1 (equal if not given)
  std::string file;             // where it was read, for errors about it
  std::string entry;            // its key path in that file ("dispersions.2")

  // Parameter x (in reference units) -> data value.
  [[nodiscard]] double to_value(double x) const;
};

// Reads one entry of the campaign's `dispersions` list and checks it against its nominal value.
// Errors (InputError naming file, key path, value, expectation): unknown keys, sigma <= 0,
// min >= max, a bound interval that excludes the nominal, relative to a zero nominal.
Dispersion parse_dispersion(const YamlMap& entry, const NominalLookup& nominal);

// Draws one value. Uses a fixed number of draws per distribution kind (one uniform; the normal
// draws of Boost's ziggurat), so the sample is a function of the engine state alone.
double sample(const Dispersion& d, RandomEngine& engine);

// Standard normal CDF and quantile (Boost.Math), for the truncated normal by inversion.
double normal_cdf(double z);
double normal_quantile(double p);

// The interval [lo, hi] in data values where samples can fall (infinite for the normal).
std::pair<double, double> value_range(const Dispersion& d);

// The same for an analysis that must cover every value: an unbounded distribution (normal) is an
// InputError naming the entry, saying that `purpose` needs the range of its values.
std::pair<double, double> bounded_value_range(const Dispersion& d, const std::string& purpose);

}  // namespace hale
