#include "sim/regression.hpp"

#include <cmath>

#include "common/error.hpp"
#include "common/yaml_access.hpp"

namespace hale::sim {
namespace {
ChannelTolerance read_tolerance(const YamlMap& m, const ChannelTolerance& fallback) {
  m.allow_only({"relative_l2", "peak"});
  return {m.number_in("relative_l2", 0.0, 1e9, fallback.relative_l2),
          m.number_in("peak", 0.0, 1e12, fallback.peak)};
}
}  // namespace

ToleranceSet load_tolerances(const std::string& path) {
  const YamlMap top(load_yaml_file(path), path);
  top.allow_only({"default", "channels"});
  ToleranceSet set;
  if (top.has("default")) set.fallback = read_tolerance(top.map("default"), set.fallback);
  if (top.has("channels")) {
    const YamlMap ch = top.map("channels");
    for (const auto& kv : ch.node()) {
      const auto name = kv.first.as<std::string>();
      set.channels.emplace_back(name, read_tolerance(ch.map(name), set.fallback));
    }
  }
  return set;
}

std::vector<ChannelComparison> compare_histories(const CsvTable& base, const std::string& base_file,
                                                 const CsvTable& run, const std::string& run_file,
                                                 const ToleranceSet& tol) {
  const Eigen::VectorXd tb = base.col("time_s", base_file);
  const Eigen::VectorXd tr = run.col("time_s", run_file);
  if (tb.size() != tr.size() || (tb - tr).cwiseAbs().maxCoeff() > 1e-9)
    throw InputError(run_file, "time_s", std::to_string(tr.size()) + " samples",
                     "the baseline's time grid (" + std::to_string(tb.size()) + " samples from " +
                         base_file + ")");
  std::vector<std::pair<std::string, ChannelTolerance>> list = tol.channels;
  if (list.empty())
    for (const auto& c : base.columns)
      if (c != "time_s") list.emplace_back(c, tol.fallback);
  std::vector<ChannelComparison> out;
  for (const auto& [name, t] : list) {
    const Eigen::VectorXd b = base.col(name, base_file);
    const Eigen::VectorXd r = run.col(name, run_file);
    ChannelComparison c;
    c.channel = name;
    c.tolerance = t;
    const double norm = b.norm();
    const double diff = (r - b).norm();
    // A channel that is zero in the baseline is compared absolutely.
    c.relative_l2 = norm > 1e-12 ? diff / norm : diff;
    c.peak = (r - b).cwiseAbs().maxCoeff();
    c.passed = c.relative_l2 <= t.relative_l2 && (t.peak < 0.0 || c.peak <= t.peak);
    out.push_back(c);
  }
  return out;
}

}  // namespace hale::sim
