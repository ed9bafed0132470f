#pragma once
// The binding of the Monte-Carlo engine to the closed-loop takeoff: the nominal value of a data
// path and one run (load the scenario variant, simulate, report the campaign metrics). Shared by
// `hale mc` and `hale study`.
#include "montecarlo/command.hpp"

namespace hale::cli {

// Binds a scenario file: one ScenarioCache per campaign, so the modes are computed once.
hale::mc::CampaignBinding bind_takeoff(const std::string& scenario_file);

}  // namespace hale::cli
