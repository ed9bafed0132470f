#pragma once
// Shared fixtures of the simulator tests: the shipped aircraft, loaded once per test program.
#include <memory>
#include <string>

#include "models/aircraft.hpp"

namespace hale::sim::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(HALE_SOURCE_DIR) + "/" + relative;
}

inline std::shared_ptr<const models::Aircraft> shipped_aircraft() {
  static const auto aircraft = models::load_aircraft(source_path("data/hale/aircraft.yaml"));
  return aircraft;
}

// The shipped aircraft with the unsteady strip aerodynamics (aerodynamics.unsteady: true).
inline std::shared_ptr<const models::Aircraft> shipped_unsteady_aircraft() {
  static const auto aircraft = models::load_aircraft(source_path("data/hale/aircraft.yaml"),
                                                     {{"aerodynamics.unsteady", "true"}});
  return aircraft;
}

}  // namespace hale::sim::testing
