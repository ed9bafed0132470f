#pragma once
// What a worst-case search covers of a campaign (docs/worstcase.md): the 1-cos family at the
// campaign's largest gust energy over its range of gradients, and, when asked, every other
// bounded dispersion (take-off airspeed, aerodynamic factors) as a searched parameter. Shared by
// `hale worst-case` and `hale study`.
#include <string>

#include "worstcase/takeoff_search.hpp"

namespace hale::cli {

void apply_campaign(const std::string& campaign_file, const std::string& scenario_file,
                    bool vary_parameters, worstcase::TakeoffSearchSettings& search);

}  // namespace hale::cli
