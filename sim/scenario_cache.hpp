#pragma once
// Loads many variants of one scenario cheaply and safely from several threads: the aircraft (its
// finite-element modes are the expensive part) and the flight-control laws are loaded once per
// distinct set of overrides and shared read-only; overrides of the aerodynamic and actuator
// uncertainty factors, which change no loaded data but the factors themselves, only copy the
// nominal aircraft. Each call returns a Scenario equal to load_scenario(path, overrides).
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "common/yaml_access.hpp"
#include "sim/scenario.hpp"

namespace hale::sim {

class ScenarioCache {
 public:
  explicit ScenarioCache(std::string scenario_file);

  // Thread-safe. Throws InputError for bad overrides, like load_scenario.
  Scenario load(const Overrides& overrides);

  // How many aircraft were built from their files (for tests and diagnostics).
  [[nodiscard]] int aircraft_loads() const;

 private:
  std::shared_ptr<const models::Aircraft> aircraft_for(const std::string& file,
                                                       const Overrides& overrides);
  std::shared_ptr<const fcs::ControlLaws> laws_for(const std::string& file,
                                                   const Overrides& overrides);

  std::string file_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const models::Aircraft>> aircraft_;
  std::map<std::string, std::shared_ptr<const fcs::ControlLaws>> laws_;
  int aircraft_loads_ = 0;
};

}  // namespace hale::sim
