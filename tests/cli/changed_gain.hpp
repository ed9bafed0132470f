#pragma once
// The shipped attitude gain times 1.1: a change of the law a regression check must see, whatever
// gain is shipped (read from data/hale/fcs.yaml, so a retune cannot make the check pass silently).
#include <sstream>
#include <string>

#include "common/yaml_access.hpp"

namespace hale::testing {

inline std::string changed_gain() {
  const double k =
      number_at_path(load_yaml_file("data/hale/fcs.yaml"), "pitch.k_theta", "data/hale/fcs.yaml");
  std::ostringstream s;
  s.precision(17);
  s << 1.1 * k;
  return s.str();
}

}  // namespace hale::testing
