// study: `hale study` (the takeoff analysis end to end, cli/study/).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <pybind11/stl.h>

#include "cli/study/study.hpp"
#include "cli/study/study_config.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "python/bindings.hpp"
#include "python/convert.hpp"

namespace hale::python {
namespace {

py::object json_file(const std::string& path) {
  if (!std::filesystem::exists(path)) return py::none();
  std::ifstream in(path);
  return to_python(nlohmann::json::parse(in));
}

py::dict run_study_binding(const py::object& config, const py::object& out, bool resume,
                           int threads, const py::object& overrides, bool figures, bool quiet) {
  study::StudyOptions o;
  o.out_dir = to_path(out);
  o.resume = resume;
  o.figures = figures;
  o.quiet = quiet;
  o.threads = threads;
  if (o.threads < 0) throw InputError("--threads", "", std::to_string(o.threads), "K >= 1");
  const std::string file = to_path(config);
  const Overrides items = to_overrides(overrides);
  int code = 0;
  {
    py::gil_scoped_release release;
    InterruptGuard::reset();  // run_study's own guard stops it between steps on Ctrl-C
    const auto c = study::load_study_config(file, items);
    code = study::run_study(c, o, std::cerr);  // progress on stderr, as hale study
  }
  if (code == kExitInterrupted)
    raise_if_interrupted("study interrupted; the steps finished before are kept in " + o.out_dir +
                         " (continue with resume=True)");
  raise_pending_signals();
  py::dict result;
  result["exit_code"] = code;
  result["claims_hold"] = code == 0;
  result["out"] = o.out_dir;
  result["report"] = o.out_dir + "/report.md";
  result["study"] = json_file(o.out_dir + "/study.json");
  result["claims"] = json_file(o.out_dir + "/claims.json");
  return result;
}

}  // namespace

void bind_study(py::module_& m) {
  m.def("study", &run_study_binding, py::arg("config") = "data/studies/takeoff.yaml",
        py::arg("out") = py::none(), py::arg("resume") = false, py::arg("threads") = 0,
        py::arg("overrides") = py::none(), py::arg("figures") = false, py::arg("quiet") = true,
        "The takeoff study of `hale study` into out (steps, claims.json, study.json, report.md). "
        "Returns a dict: "
        "exit_code (0: every claim holds), claims_hold, out, report, study, claims.");
}

}  // namespace hale::python
