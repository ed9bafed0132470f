// monte_carlo: `hale mc` itself (mc::run_campaign_command with the takeoff binding), with the
// records read back from its output folder as arrays.
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <pybind11/stl.h>
#include <sstream>

#include "cli/takeoff_binding.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "montecarlo/command.hpp"
#include "montecarlo/engine.hpp"
#include "montecarlo/record.hpp"
#include "python/bindings.hpp"
#include "python/convert.hpp"

namespace hale::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  return nlohmann::json::parse(in);
}

// The sorted records of a finished campaign (records.jsonl) as one array per field; NaN where a
// run has no value (a failed run has no deviation, a metric may be absent).
py::dict records_dict(const mc::Campaign& campaign, const std::string& dir,
                      const std::vector<double>& time_s) {
  std::vector<mc::RunRecord> records;
  {
    std::ifstream in(dir + "/records.jsonl");
    if (!in) throw InputError(dir + "/records.jsonl: cannot be read");
    for (std::string line; std::getline(in, line);)
      if (!line.empty())
        records.push_back(mc::record_from_json(campaign, nlohmann::json::parse(line)));
  }
  const auto n = static_cast<py::ssize_t>(records.size());
  const auto nd = static_cast<py::ssize_t>(campaign.dispersions.size());
  const auto nt = static_cast<py::ssize_t>(time_s.size());
  py::array_t<std::int64_t> index(n);
  py::array_t<double> samples({n, nd}), end(n), max_abs(n), t_max(n), deviation({n, nt});
  auto s = samples.mutable_unchecked<2>();
  auto dev = deviation.mutable_unchecked<2>();
  py::list status, reason, names;
  std::map<std::string, std::vector<double>> metrics;
  for (const auto& r : records)
    for (const auto& [name, value] : r.metrics)
      metrics.emplace(name, std::vector<double>(records.size(), kNaN));
  for (py::ssize_t i = 0; i < n; ++i) {
    const mc::RunRecord& r = records[static_cast<std::size_t>(i)];
    index.mutable_at(i) = r.index;
    status.append(std::string(mc::to_string(r.status)));
    reason.append(r.reason);
    for (py::ssize_t k = 0; k < nd; ++k)
      s(i, k) = static_cast<std::size_t>(k) < r.samples.size()
                    ? r.samples[static_cast<std::size_t>(k)]
                    : kNaN;
    for (const auto& [name, value] : r.metrics) metrics[name][static_cast<std::size_t>(i)] = value;
    end.mutable_at(i) = r.has_deviation ? r.deviation_end : kNaN;
    max_abs.mutable_at(i) = r.has_deviation ? r.deviation_max_abs : kNaN;
    t_max.mutable_at(i) = r.has_deviation ? r.time_of_max_abs_s : kNaN;
    for (py::ssize_t k = 0; k < nt; ++k)
      dev(i, k) = r.has_deviation && static_cast<std::size_t>(k) < r.deviation.size()
                      ? r.deviation[static_cast<std::size_t>(k)]
                      : kNaN;
  }
  for (const auto& d : campaign.dispersions) names.append(d.key);
  py::dict out;
  out["index"] = index;
  out["status"] = status;
  out["reason"] = reason;
  out["sample_names"] = names;
  out["samples"] = samples;
  py::dict m;
  for (const auto& [name, values] : metrics) m[py::str(name)] = to_array(values);
  out["metrics"] = m;
  out["channel"] = campaign.deviation.channel;
  out["deviation_end"] = end;
  out["deviation_max_abs"] = max_abs;
  out["time_of_max_abs_s"] = t_max;
  out["time_s"] = to_array(time_s);
  out["deviation"] = deviation;
  return out;
}

py::dict monte_carlo(const py::object& campaign, const py::object& out, const py::object& runs,
                     int threads, const py::object& seed, bool resume, const py::object& bound,
                     const py::object& overrides, bool progress, const py::object& only,
                     bool dry_run) {
  mc::CampaignOptions o;
  o.campaign_file = to_path(campaign);
  o.out_dir = to_path(out);
  if (!runs.is_none()) o.runs = runs.cast<std::int64_t>();
  o.threads = threads;
  if (!seed.is_none()) {
    const py::int_ value = seed.cast<py::int_>();
    if (value < py::int_(0) || value > py::int_(std::numeric_limits<std::uint64_t>::max()))
      throw InputError("--seed", "", py::repr(value).cast<std::string>(),
                       "an integer in [0, 2^64)");
    o.seed = value.cast<std::uint64_t>();
  }
  o.resume = resume;
  if (!bound.is_none()) o.bound = bound.cast<double>();
  for (const auto& item : to_overrides(overrides)) o.set.push_back(item.path + "=" + item.value);
  o.quiet = !progress;
  if (!only.is_none()) o.only = only.cast<std::int64_t>();
  o.dry_run = dry_run;

  // The engine's outcome and the campaign as run, kept by the execution hook.
  std::optional<mc::Campaign> ran;
  mc::CampaignOutcome outcome;
  mc::CampaignExecution execution;
  execution.run = [&](const mc::Campaign& c, const mc::RunFunction& f, const mc::EngineOptions& e) {
    ran = c;
    outcome = mc::run_campaign(c, f, e);
    return outcome;
  };
  std::ostringstream text;
  int code = 0;
  {
    // Ctrl-C while the campaign runs: the engine's handler (InterruptGuard) stops it between
    // runs, as for `hale mc`, with every finished record in the journal.
    py::gil_scoped_release release;
    InterruptGuard::reset();
    code = mc::run_campaign_command(o, cli::bind_takeoff, text, execution);
  }
  if (code == kExitInterrupted) {
    const std::string message = "campaign interrupted after " + std::to_string(outcome.ran) +
                                " runs; " + std::to_string(outcome.resumed + outcome.ran) + " of " +
                                std::to_string(outcome.runs) + " are in " + o.out_dir +
                                " (continue with resume=True)";
    PyErr_SetString(PyExc_KeyboardInterrupt, message.c_str());
    throw py::error_already_set();
  }
  raise_pending_signals();

  py::dict result;
  result["out"] = o.out_dir;
  if (o.dry_run) {
    result["state"] = "dry_run";
    result["samples_csv"] = o.out_dir + "/samples.csv";
    return result;
  }
  if (o.only) {
    result["state"] = code == 0 ? "complete" : "reference_failed";
    if (code == 0) result["record"] = to_python(nlohmann::json::parse(text.str()));
    return result;
  }
  result["runs"] = outcome.runs;
  result["resumed"] = outcome.resumed;
  result["ran"] = outcome.ran;
  result["wall_s"] = outcome.wall_s;
  if (outcome.state == mc::CampaignState::kReferenceFailed) {
    result["state"] = "reference_failed";
    result["reason"] = outcome.reason;
    return result;
  }
  result["state"] = "complete";
  result["summary"] = to_python(outcome.summary);
  const nlohmann::json reference = read_json(o.out_dir + "/reference.json");
  result["reference"] = to_python(reference);
  result["records"] =
      records_dict(*ran, o.out_dir, reference.at("time_s").get<std::vector<double>>());
  return result;
}

}  // namespace

void bind_mc(py::module_& m) {
  m.def("monte_carlo", &monte_carlo, py::arg("campaign"), py::arg("out"),
        py::arg("runs") = py::none(), py::arg("threads") = 0, py::arg("seed") = py::none(),
        py::arg("resume") = false, py::arg("bound") = py::none(), py::arg("overrides") = py::none(),
        py::arg("progress") = false, py::arg("only") = py::none(), py::arg("dry_run") = false,
        "Runs a Monte-Carlo campaign as `hale mc` (same journal, records and summary files in "
        "out). Returns a "
        "dict: state, runs, resumed, ran, wall_s, summary, reference, records (arrays). Ctrl-C "
        "raises "
        "KeyboardInterrupt with the finished runs kept; resume=True continues.");
}

}  // namespace hale::python
