// hale linearize's checks and settings (requests.hpp).
#include <string>

#include "cli/app/requests.hpp"
#include "cli/options.hpp"
#include "common/error.hpp"

namespace hale::app {

void check_linearize_request(const LinearizeRequest& r) {
  using hale::cli::require_option_in;
  // The analysis model has a few dozen states; the takeoff a few tens of seconds, so a grid step
  // below a millisecond only multiplies the export's size.
  require_option_in("linearize", "--order", r.order, 0, 1000, "states (0: no reduction)");
  linearize::reduction_method(r.reduction, "--reduction");
  require_option_in("linearize", "--grid-s", r.grid_s, 1e-3, 1.0, "s");
  if (!(r.bound > 0.0 && r.bound < 1.0))
    throw InputError("hale linearize", "--bound", std::to_string(r.bound),
                     "0 < b < 1 (well-posed disk)");
  require_option_in("linearize", "--extra-delay-s", r.extra_delay_s, 0.0, 1.0, "s");
  if (r.gust_energy_m3ps2)
    require_option_in("linearize", "--gust-energy", *r.gust_energy_m3ps2, 1e-6, 1e3, "m^3/s^2");
  if (r.gust_airspeed_mps)
    require_option_in("linearize", "--gust-airspeed-mps", *r.gust_airspeed_mps, 1.0, 100.0, "m/s");
}

linearize::TakeoffAnalysisSettings takeoff_analysis_settings(const LinearizeRequest& r,
                                                             const std::string& scenario_file,
                                                             const sim::Scenario& scenario) {
  linearize::TakeoffAnalysisSettings s;
  s.grid_s = r.grid_s;
  s.order = r.order;
  s.reduction = linearize::reduction_method(r.reduction, "--reduction");
  s.bound = r.bound;
  s.extra_sensor_delay_s = r.extra_delay_s;
  s.wind.campaign_file =
      r.campaign_file ? *r.campaign_file : linearize::campaign_for_scenario(scenario_file);
  if (!s.wind.campaign_file.empty() && r.parameter_channels)
    s.parameters =
        linearize::campaign_parameter_ranges(s.wind.campaign_file, scenario.aircraft->uncertainty);
  s.reference_trajectory = r.reference_trajectory;
  if (r.gust_energy_m3ps2) s.wind.energy_m3ps2 = *r.gust_energy_m3ps2;
  if (r.gust_airspeed_mps) s.wind.airspeed_mps = *r.gust_airspeed_mps;
  return s;
}

}  // namespace hale::app
