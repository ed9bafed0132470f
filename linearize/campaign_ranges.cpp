#include "linearize/campaign_ranges.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>

#include "common/dispersion.hpp"
#include "common/error.hpp"

namespace hale::linearize {
namespace {

constexpr const char* kFactorPrefix = "aircraft.uncertainty.";

struct FactorKey {
  const char* key;
  DerivativeFactor factor;
};
constexpr std::array<FactorKey, 3> kCoveredFactors = {{
    {"aircraft.uncertainty.cm_alpha_factor", DerivativeFactor::kCmAlpha},
    {"aircraft.uncertainty.cm_q_factor", DerivativeFactor::kCmQ},
    {"aircraft.uncertainty.cl_alpha_factor", DerivativeFactor::kClAlpha},
}};

std::string covered_list() {
  std::string out;
  for (const auto& f : kCoveredFactors) out += (out.empty() ? "" : ", ") + std::string(f.key);
  return out;
}

}  // namespace

double factor_value(const models::UncertaintyFactors& u, DerivativeFactor f) {
  switch (f) {
    case DerivativeFactor::kCmAlpha:
      return u.cm_alpha;
    case DerivativeFactor::kCmQ:
      return u.cm_q;
    case DerivativeFactor::kClAlpha:
      return u.cl_alpha;
  }
  throw LogicError("unknown derivative factor");
}

std::pair<double, double> dispersion_range(const YamlMap& d, double nominal,
                                           const std::string& purpose) {
  return bounded_value_range(parse_dispersion(d, [nominal](const std::string&) { return nominal; }),
                             purpose);
}

std::vector<ParameterRange> campaign_parameter_ranges(
    const std::string& file, const models::UncertaintyFactors& aircraft_factors) {
  const YamlMap root(load_yaml_file(file), file);
  if (root.has("set")) {
    const YamlMap set = root.map("set");
    for (const auto& entry : set.node()) {
      const auto key = entry.first.as<std::string>();
      if (key.rfind(kFactorPrefix, 0) == 0)
        set.fail(key, set.text(key),
                 "no derivative factor in the campaign's set: the analysis is made about the "
                 "scenario as "
                 "given (set the factor in the scenario, or disperse it)");
    }
  }
  std::vector<ParameterRange> out;
  if (!root.has("dispersions")) return out;
  const YamlList list = root.list("dispersions");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap d = list.map(i);
    const std::string key = d.text("key");
    if (key.rfind(kFactorPrefix, 0) != 0) continue;
    const auto covered = std::find_if(kCoveredFactors.begin(), kCoveredFactors.end(),
                                      [&](const FactorKey& f) { return key == f.key; });
    if (covered == kCoveredFactors.end())
      d.fail("key", key,
             "a factor the parameter channels carry (" + covered_list() +
                 "), or no parameter channels (hale linearize --no-parameter-channels, study "
                 "iqc.parameter_cover: false)");
    const auto [lo, hi] = dispersion_range(d, factor_value(aircraft_factors, covered->factor),
                                           "the parameter channel");
    out.push_back({covered->factor, lo, hi});
  }
  return out;
}

}  // namespace hale::linearize
