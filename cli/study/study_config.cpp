#include "cli/study/study_config.hpp"

#include <filesystem>
#include <sstream>

#include "cli/takeoff_binding.hpp"
#include "common/error.hpp"
#include "montecarlo/command.hpp"
#include "sim/scenario.hpp"

namespace hale::study {
namespace {

StudyConfig read_study_config(const std::string& path, const Overrides& all_overrides);

// The trajectory cover's key must be one the campaign disperses: otherwise the cover would be
// skipped while the report still named it.
void check_trajectory_cover(const StudyConfig& c, const mc::Campaign& campaign) {
  if (c.trajectory_cover.empty()) return;
  std::string keys;
  for (const auto& d : campaign.dispersions) {
    if (d.key == c.trajectory_cover) return;
    keys += (keys.empty() ? "" : ", ") + d.key;
  }
  throw InputError(c.file, "iqc.trajectory_cover.key", c.trajectory_cover,
                   "none, or a key " + c.campaign_file + " disperses: " + keys);
}

// The scenario as the steps load it (the model overrides; the nominal run and the linearisation
// turn the wind and the noise off, which reads no other file) and the campaign as step 6 runs it
// (the model overrides as its --set): every file read on the way, with the study file's own read.
void record_data_files(StudyConfig& c, const InputRecorder& recorder) {
  (void)sim::load_scenario(c.scenario_file, c.model_overrides);
  mc::CampaignOptions o;
  o.campaign_file = c.campaign_file;
  for (const auto& m : c.model_overrides) o.set.push_back(m.path + "=" + m.value);
  mc::CampaignBinding binding;
  const mc::Campaign campaign = mc::prepare_campaign(o, cli::bind_takeoff, binding, true);
  check_trajectory_cover(c, campaign);
  const std::filesystem::path folder = std::filesystem::path(c.file).parent_path();
  c.data_files = mc::relative_data_files(recorder.files(), folder.empty() ? "." : folder.string());
}

}  // namespace

StudyConfig load_study_config(const std::string& path, const Overrides& all_overrides) {
  const InputRecorder recorder;
  StudyConfig c = read_study_config(path, all_overrides);
  record_data_files(c, recorder);
  return c;
}

namespace {

StudyConfig read_study_config(const std::string& path, const Overrides& all_overrides) {
  Overrides overrides, model;
  for (const auto& o : all_overrides) {
    const bool is_model = o.path.starts_with("aircraft.") || o.path.starts_with("fcs.") ||
                          o.path.starts_with("scenario.");
    (is_model ? model : overrides).push_back(o);
  }
  YAML::Node root = load_yaml_file(path);
  apply_overrides(root, overrides, path);
  const YamlMap top(root, path);
  top.allow_only({"name", "scenario", "campaign", "linearize", "iqc", "lower_bounds", "monte_carlo",
                  "claims", "paper"});
  StudyConfig c;
  c.file = path;
  std::ostringstream text;
  text << root;
  for (const auto& o : model) text << "\n# model override: " << o.path << "=" << o.value;
  c.text = text.str();
  c.model_overrides = model;
  c.name = top.text("name", "study");
  c.scenario_file = top.file_path("scenario");
  c.campaign_file = top.file_path("campaign");
  if (top.has("linearize")) {
    const YamlMap l = top.map("linearize");
    l.allow_only({"order", "reduction", "grid_s"});
    c.order = l.integer("order", c.order);
    if (c.order < 0 || c.order > 1000)
      l.fail("order", std::to_string(c.order), "an order in [0, 1000] (0: no reduction)");
    c.reduction = l.choice("reduction", {"groups", "balanced", "balanced-truncated"}, c.reduction);
    c.grid_s = l.number_in("grid_s", 1e-3, 1.0, c.grid_s);
  }
  const YamlMap q = top.map("iqc");
  q.allow_only({"threads", "design_bound", "bound_sweep", "horizons_s", "horizon_bound",
                "replay_bound", "trajectory_cover", "parameter_cover"});
  c.parameter_cover = q.flag("parameter_cover", c.parameter_cover);
  c.threads = q.integer("threads", 0);
  if (c.threads < 0 || c.threads > 1024)
    q.fail("threads", std::to_string(c.threads), "0 (all cores) or a count up to 1024");
  c.design_bound = q.number_in("design_bound", 1e-6, 0.999);
  const YamlMap s = q.map("bound_sweep");
  s.allow_only({"start", "step", "stop", "resolution"});
  c.sweep.start = s.number_in("start", 0.0, 0.999);
  c.sweep.step = s.number_in("step", 1e-4, 0.999);
  c.sweep.stop = s.number_in("stop", c.sweep.start, 0.999);
  c.sweep.resolution = s.number_in("resolution", 1e-5, c.sweep.step, std::min(0.01, c.sweep.step));
  if ((c.sweep.stop - c.sweep.start) / c.sweep.step > 1000.0)
    s.fail("step", s.text("step"),
           "at most 1000 analyses over [start, stop] (each is a full bound)");
  c.horizons_s = q.numbers("horizons_s");
  if (c.horizons_s.empty() || c.horizons_s.size() > 100)
    q.fail("horizons_s", std::to_string(c.horizons_s.size()) + " times",
           "1 to 100 final times after release [s]");
  for (std::size_t i = 0; i < c.horizons_s.size(); ++i) {
    if (!(c.horizons_s[i] > 0.0 && c.horizons_s[i] <= 1e4) ||
        (i > 0 && !(c.horizons_s[i] > c.horizons_s[i - 1])))
      q.fail("horizons_s", std::to_string(c.horizons_s[i]),
             "increasing times in (0, 1e4] s after release");
  }
  c.horizon_bound = q.number_in("horizon_bound", 0.0, 0.999, c.design_bound);
  if (q.has("trajectory_cover")) {
    const YamlMap tc = q.map("trajectory_cover");
    tc.allow_only({"key", "samples", "tolerance", "grid_points"});
    c.trajectory_cover = tc.text("key");
    if (c.trajectory_cover == "none") c.trajectory_cover.clear();
    c.trajectory_samples = tc.integer_in("samples", 2, 1000, c.trajectory_samples);
    c.trajectory_tolerance = tc.number_in("tolerance", 1e-4, 1.0, c.trajectory_tolerance);
    c.trajectory_grid_points = tc.integer_in("grid_points", 3, 65, c.trajectory_grid_points);
  }
  c.replay_bound = q.number_in("replay_bound", 0.0, 0.999, 0.001);
  if (top.has("lower_bounds")) {
    const YamlMap lb = top.map("lower_bounds");
    lb.allow_only({"enabled", "other_bounds", "nodes", "iterations", "gust_grid"});
    c.lower_bounds = lb.flag("enabled", true);
    c.lower_other_bounds = lb.integer("other_bounds", c.lower_other_bounds);
    if (c.lower_other_bounds < 0 || c.lower_other_bounds > 50)
      lb.fail("other_bounds", std::to_string(c.lower_other_bounds),
              "0 to 50 further b of the sweep");
    c.lower_nodes = lb.integer("nodes", c.lower_nodes);
    if (c.lower_nodes < 2 || c.lower_nodes > 2001)
      lb.fail("nodes", std::to_string(c.lower_nodes), "2 to 2001 nodes of the wind");
    c.lower_iterations = lb.integer("iterations", c.lower_iterations);
    if (c.lower_iterations < 0 || c.lower_iterations > 100)
      lb.fail("iterations", std::to_string(c.lower_iterations), "0 to 100 ascent iterations");
    c.lower_gust_grid = lb.integer("gust_grid", c.lower_gust_grid);
    if (c.lower_gust_grid < 2 || c.lower_gust_grid > 100)
      lb.fail("gust_grid", std::to_string(c.lower_gust_grid),
              "2 to 100 gradients and starts of the 1-cos grid");
  }
  if (top.has("monte_carlo")) {
    const YamlMap m = top.map("monte_carlo");
    m.allow_only({"runs"});
    if (m.has("runs")) {
      const int runs = m.integer("runs");
      if (runs < 1 || runs > mc::kMaxRuns)
        m.fail("runs", std::to_string(runs), "1 to " + std::to_string(mc::kMaxRuns) + " runs");
      c.runs = runs;
    }
  }
  if (top.has("claims")) {
    const YamlMap cl = top.map("claims");
    cl.allow_only({"replay_tolerance"});
    c.replay_tolerance = cl.number_in("replay_tolerance", 0.0, 1.0, c.replay_tolerance);
  }
  if (top.has("paper")) {
    const YamlMap p = top.map("paper");
    for (const auto& kv : root["paper"]) {
      // A published number (finite, as every number read) or a text such as a figure's name.
      const std::string key = kv.first.Scalar();
      double number = 0.0;
      if (YAML::convert<double>::decode(kv.second, number))
        c.paper[key] = p.number(key);
      else
        c.paper[key] = p.text(key);
    }
  }
  return c;
}

}  // namespace
}  // namespace hale::study
