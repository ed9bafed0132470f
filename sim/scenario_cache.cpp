#include "sim/scenario_cache.hpp"

#include "common/error.hpp"

namespace hale::sim {
namespace {

// The factors that act in the right-hand side or the trim only: changing them needs no reload.
bool is_light_uncertainty(const std::string& path) {
  for (const char* key :
       {"uncertainty.cm_alpha_factor", "uncertainty.cm_q_factor", "uncertainty.cl_alpha_factor",
        "uncertainty.cd0_factor", "uncertainty.actuator_bandwidth_factor"})
    if (path == key) return true;
  return false;
}

std::string key_of(const std::string& file, const Overrides& overrides) {
  std::string k = file;
  for (const auto& o : overrides) k += '\n' + o.path + '=' + o.value;
  return k;
}

}  // namespace

ScenarioCache::ScenarioCache(std::string scenario_file) : file_(std::move(scenario_file)) {}

int ScenarioCache::aircraft_loads() const {
  const std::lock_guard lock(mutex_);
  return aircraft_loads_;
}

std::shared_ptr<const models::Aircraft> ScenarioCache::aircraft_for(const std::string& file,
                                                                    const Overrides& overrides) {
  Overrides heavy;
  Overrides light;
  for (const auto& o : overrides) (is_light_uncertainty(o.path) ? light : heavy).push_back(o);
  std::shared_ptr<const models::Aircraft> base;
  {
    const std::lock_guard lock(mutex_);
    auto& slot = aircraft_[key_of(file, heavy)];
    if (!slot) {
      slot = models::load_aircraft(file, heavy);
      ++aircraft_loads_;
    }
    base = slot;
  }
  if (light.empty()) return base;
  auto copy = std::make_shared<models::Aircraft>(*base);
  copy->uncertainty = models::apply_uncertainty_overrides(base->uncertainty, light, file);
  return copy;
}

std::shared_ptr<const fcs::ControlLaws> ScenarioCache::laws_for(const std::string& file,
                                                                const Overrides& overrides) {
  const std::lock_guard lock(mutex_);
  auto& slot = laws_[key_of(file, overrides)];
  if (!slot)
    slot = std::make_shared<const fcs::ControlLaws>(fcs::load_control_laws_file(file, overrides));
  return slot;
}

Scenario ScenarioCache::load(const Overrides& overrides) {
  check_override_documents(overrides);
  YAML::Node root = load_yaml_file(file_);
  const Overrides own = overrides_with_prefix(overrides, "scenario");
  apply_overrides(root, own, file_);
  const YamlMap top(root, file_);
  const auto aircraft =
      aircraft_for(top.file_path("aircraft"), overrides_with_prefix(overrides, "aircraft"));
  std::shared_ptr<const fcs::ControlLaws> laws;
  if (top.text("fcs") != "none")
    laws = laws_for(top.file_path("fcs"), overrides_with_prefix(overrides, "fcs"));
  else if (!overrides_with_prefix(overrides, "fcs").empty())
    throw InputError(file_, "fcs", "none", "flight-control laws for the fcs.* overrides");
  return load_scenario_with(file_, own, aircraft, laws);
}

}  // namespace hale::sim
