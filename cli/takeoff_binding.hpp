#pragma once
// The binding of the Monte-Carlo engine to the closed-loop takeoff: the nominal value of a data
// path and one run (load the scenario variant, simulate, report the campaign metrics). Shared by
// `hale mc` and `hale study`.
#include "montecarlo/command.hpp"

namespace hale::cli {

// Binds a scenario file: one ScenarioCache per campaign, so the modes are computed once; its
// load_data loads a case's scenario, aircraft and laws with every file they name (for the
// campaign's data files, mc::record_data_files).
hale::mc::CampaignBinding bind_takeoff(const std::string& scenario_file);

}  // namespace hale::cli
