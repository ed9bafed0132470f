#pragma once
// Gold-standard regression of time histories (as OpenFAST's reg_tests): every compared channel's
// relative L2 error ||run - baseline|| / ||baseline|| and peak error max |run - baseline| against
// per-channel tolerances. A missing channel or a different time grid is bad input.
#include <string>
#include <vector>

#include "common/csv.hpp"

namespace hale::sim {

struct ChannelTolerance {
  double relative_l2 = 1e-3;
  double peak = -1.0;  // absolute, in the channel's unit; < 0: not checked
};

struct ToleranceSet {
  ChannelTolerance fallback;
  std::vector<std::pair<std::string, ChannelTolerance>> channels;  // empty: every baseline channel
};

struct ChannelComparison {
  std::string channel;
  double relative_l2 = 0.0;
  double peak = 0.0;
  ChannelTolerance tolerance;
  bool passed = true;
};

// Reads a tolerance file (YAML: `default: {relative_l2, peak}`, `channels: {name: {...}}`).
ToleranceSet load_tolerances(const std::string& path);

std::vector<ChannelComparison> compare_histories(const CsvTable& baseline,
                                                 const std::string& baseline_file,
                                                 const CsvTable& run, const std::string& run_file,
                                                 const ToleranceSet& tolerances);

}  // namespace hale::sim
