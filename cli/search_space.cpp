#include "cli/search_space.hpp"

#include <algorithm>

#include "cli/takeoff_binding.hpp"
#include "common/error.hpp"
#include "montecarlo/campaign.hpp"

namespace hale::cli {

void apply_campaign(const std::string& campaign_file, const std::string& scenario_file,
                    bool vary_parameters, worstcase::TakeoffSearchSettings& search) {
  const auto nominal = bind_takeoff(scenario_file).nominal;
  const mc::Campaign campaign = mc::load_campaign(campaign_file, nominal);
  for (const auto& o : campaign.common)
    if (o.path == "scenario.wind.gust.energy_m3ps2") search.gust_energy_m3ps2 = std::stod(o.value);
  for (const Dispersion& d : campaign.dispersions) {
    const auto [lo, hi] = value_range(d);
    const bool wind = d.key.rfind("scenario.wind.", 0) == 0;
    if (d.key == "scenario.wind.gust.gradient_m") {
      search.gradient_min_m = lo;
      search.gradient_max_m = hi;
    } else if (d.key == "scenario.wind.gust.energy_m3ps2") {
      search.gust_energy_m3ps2 = hi;
    } else if (!wind && vary_parameters) {
      if (!std::isfinite(lo) || !std::isfinite(hi))
        throw InputError(
            campaign_file, d.key, "normal",
            "a bounded dispersion to search over (uniform, truncated_normal, discrete)");
      if (hi > lo) search.parameters.push_back({d.key, d.nominal, lo, hi});
    }
  }
}

}  // namespace hale::cli
