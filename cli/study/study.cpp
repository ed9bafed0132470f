// The study's orchestration: steps in order, each skipped on --resume when its step.json exists
// with the same fingerprint (the study file, its settings and every data file the steps read),
// then claims, figures and the report.
#include "cli/study/study.hpp"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>

#include "cli/study/study_steps.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/input_file.hpp"
#include "common/interrupt.hpp"
#include "common/timing.hpp"
#include "montecarlo/campaign.hpp"

namespace hale::study {
namespace {
using nlohmann::json;
namespace fs = std::filesystem;

// A record this study wrote (study.json, a step's step.json), read back on --resume. One that does
// not parse was changed by hand or by another program: bad input, named, not an internal error.
json read_study_record(const std::string& path) {
  const std::string text = read_input_file(path);
  try {
    json j = json::parse(text);
    if (!j.is_object()) throw InputError(path, "", "", "a JSON object written by hale study");
    return j;
  } catch (const json::exception& e) {
    throw InputError(path, "", "",
                     std::string("a JSON record written by hale study (") + e.what() +
                         "); remove the folder or use another --out");
  }
}

// FNV-1a of the study text (with the options that change results) and of every data file the
// steps read (StudyConfig::data_files).
std::string fingerprint(const StudyConfig& c) {
  std::string canon = c.text;
  for (const auto& f : c.data_files) canon += "\nfile:" + f.path + "=" + f.digest;
  return content_digest(canon);
}

// A study made with other settings or other data is not continued: its finished steps would be
// kept beside steps computed now. The message names every data file that changed.
[[noreturn]] void refuse_resume(const StudyConfig& c, const std::string& out_dir,
                                const std::string& marker, const json& m, const std::string& fp) {
  const fs::path parent = fs::path(c.file).parent_path();
  const std::string folder = parent.empty() ? std::string(".") : parent.string();
  if (m.contains("data_files")) {
    const auto changes = mc::data_file_changes(mc::data_files_from_json(m["data_files"], marker),
                                               c.data_files, folder, "the study");
    if (!changes.empty()) {
      std::string text;
      for (const auto& line : changes) text += (text.empty() ? "" : "; ") + line;
      throw InputError(marker + ": " + text +
                       ": resuming would keep steps computed with other data (restore the file, or "
                       "use another --out)");
    }
  } else if (!c.data_files.empty()) {
    throw InputError(
        out_dir, "--resume", m.value("fingerprint", ""),
        "a study that lists its data files (this one was started by an earlier version, so its "
        "steps may rest on other data; use another --out)");
  }
  throw InputError(out_dir, "--resume", m.value("fingerprint", ""),
                   "a study made from the same study file and settings (fingerprint " + fp + ")");
}

struct Step {
  const char* name;
  const char* title;
  // Runs the step; its result (study_results.hpp) as step.json and study.json keep it.
  std::function<json(const StudyConfig&, const StepContext&)> run;
  // For a step that later ones cannot do without: why it failed, or none when it succeeded.
  std::optional<std::string> (*failure)(const StudyResults&);
};

std::optional<std::string> nominal_failure(const StudyResults& r) {
  if (r.nominal->ok) return std::nullopt;
  return r.nominal->reason;
}
std::optional<std::string> linearize_failure(const StudyResults& r) {
  if (r.linearize->ok) return std::nullopt;
  return r.linearize->reason;
}

// Keeps a step's result read back from its step.json; one that is not such a result was changed
// by hand or written by another version: bad input, named.
void keep_saved(StudyResults& results, const std::string& step, const json& saved,
                const std::string& record) {
  try {
    results.keep(step, saved.at("result"));
  } catch (const json::exception& e) {
    throw InputError(record, "result", "",
                     std::string("the result of step ") + step + " written by hale study (" +
                         e.what() + "); remove the folder or use another --out");
  }
}

}  // namespace

int run_study(const StudyConfig& c, const StudyOptions& o, std::ostream& log) {
  check_study_inputs(c);  // bad input before any step spends compute on it
  const std::string fp = fingerprint(c);
  prepare_output_folder(o.out_dir, "--out");
  const std::string marker = o.out_dir + "/study.json";
  if (fs::exists(marker) && !o.resume) {
    // A finished or interrupted study is never overwritten silently.
    throw InputError(o.out_dir, "--out", o.out_dir,
                     "an empty folder, or --resume to continue the study in it");
  }
  if (o.resume && fs::exists(marker)) {
    const json m = read_study_record(marker);
    if (m.value("fingerprint", "") != fp) refuse_resume(c, o.out_dir, marker, m, fp);
  }
  const json data_files = mc::data_files_json(c.data_files);
  const json running = {
      {"study", c.file}, {"fingerprint", fp}, {"data_files", data_files}, {"state", "running"}};
  write_text_file(marker, running.dump(2) + "\n");

  const Step steps[] = {
      {kNominalStep, "nominal takeoff", step_nominal, nominal_failure},
      {kLinearizeStep, "linearisation and the analysis interconnection", step_linearize,
       linearize_failure},
      {kBoundsStep, "IQC bound at the design margin and the sweep over b", step_bounds, nullptr},
      {kHorizonsStep, "IQC bounds over horizons (envelope)", step_horizons, nullptr},
      {kWorstCaseStep, "worst-case wind replayed in the nonlinear simulation", step_worst_case,
       nullptr},
      {kMonteCarloStep, "Monte-Carlo campaign", step_montecarlo, nullptr},
      {kLowerBoundsStep, "lower bounds: the worst-case search beside the bounds", step_lower_bounds,
       nullptr},
  };
  const std::string of = "/" + std::to_string(std::size(steps)) + "] ";
  json done = json::object();  // the results as study.json keeps them
  StudyResults results;        // the same, typed, for the later steps, the claims and the report
  StepContext x;
  x.study_dir = o.out_dir;
  x.threads = o.threads > 0 ? o.threads : c.threads;
  x.resume = o.resume;
  x.quiet = o.quiet;
  x.done = &results;
  x.log = &log;
  int index = 0;
  std::string stopped;
  const InterruptGuard guard;  // Ctrl-C ends the study between steps (common/interrupt.hpp)
  std::string interrupted;     // the step during which it came
  for (const Step& s : steps) {
    ++index;
    x.dir = o.out_dir + "/" + s.name;
    const std::string record = x.dir + "/step.json";
    if (o.resume && fs::exists(record)) {
      json saved = read_study_record(record);
      if (saved.value("fingerprint", "") == fp) {
        keep_saved(results, s.name, saved, record);
        // A step that failed is not finished work: it runs again, and stops the study again if
        // it fails again (the later steps cannot do without it).
        if (s.failure == nullptr || !s.failure(results)) {
          done[s.name] = saved["result"];
          log << "[" << index << of << s.title << ": done before, kept\n";
          continue;
        }
        log << "[" << index << of << s.title << ": failed before, run again\n";
      }
    }
    log << "[" << index << of << s.title << " ...\n";
    fs::create_directories(x.dir);
    const auto t0 = std::chrono::steady_clock::now();
    json result = s.run(c, x);
    const double secs = seconds_since(t0);
    if (interrupt_requested()) {
      // What the step computed may be cut short: it is not kept (a campaign keeps its journal).
      interrupted = s.name;
      break;
    }
    log << "[" << index << of << s.title << ": " << secs << " s\n";
    done[s.name] = result;
    // Kept as --resume will read it back from step.json.
    results.keep(s.name, result);
    write_text_file(record, json{{"fingerprint", fp}, {"result", result}}.dump(2) + "\n");
    if (s.failure != nullptr) {
      if (const std::optional<std::string> failure = s.failure(results)) {
        stopped = std::string(s.name) + " failed: " + *failure;
        log << "study stopped: " << stopped << "\n";
        break;
      }
    }
  }

  if (!interrupted.empty()) {
    write_text_file(marker, json{{"study", c.file},
                                 {"fingerprint", fp},
                                 {"data_files", data_files},
                                 {"state", "interrupted"},
                                 {"stopped", "interrupted in " + interrupted},
                                 {"steps", done}}
                                    .dump(2) +
                                "\n");
    log << "study interrupted in step " << interrupted << "; the steps before it are kept in "
        << o.out_dir << " (continue with --resume)\n";
    return kExitInterrupted;
  }
  const json claims = check_claims(c, results, o.out_dir);
  bool all = stopped.empty();
  for (const json& cl : claims) all = all && cl["holds"].get<bool>();
  write_text_file(o.out_dir + "/claims.json", claims.dump(2) + "\n");

  json m = {{"study", c.file},
            {"fingerprint", fp},
            {"data_files", data_files},
            {"state", stopped.empty() ? "finished" : "stopped"},
            {"stopped", stopped},
            {"claims_hold", all},
            {"steps", done}};
  write_text_file(marker, m.dump(2) + "\n");  // the figures read the steps' results from it
  std::string figures_note;
  if (o.figures && stopped.empty()) {
    // Debian's interpreter, where python3-matplotlib installs, before any other on the PATH.
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd =
        python + " \"" HALE_SCRIPTS_DIR "/plot-study.py\" \"" + o.out_dir + "\"";
    log << "figures: " << cmd << "\n";
    if (std::system(cmd.c_str()) != 0) {
      figures_note =
          "scripts/plot-study.py failed (it needs Debian's python3-matplotlib: "
          "scripts/install-deps.sh)";
      all = false;
    }
  }
  write_report(c, results, claims, o.out_dir);
  m["claims_hold"] = all;
  m["figures"] = figures_note;
  write_text_file(marker, m.dump(2) + "\n");

  for (const json& cl : claims)
    log << (cl["holds"].get<bool>() ? "claim holds: " : "CLAIM FAILS: ")
        << cl["name"].get<std::string>() << " - " << cl["detail"].get<std::string>() << "\n";
  if (!figures_note.empty()) log << "error: " << figures_note << "\n";
  log << "report: " << o.out_dir << "/report.md\n";
  return all ? 0 : 1;
}

}  // namespace hale::study
