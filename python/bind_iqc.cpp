// iqc: `hale iqc` on a problem file, or on an LTV system given as numpy arrays (written to a
// temporary .mat file and read by the same reader, so the same checks and messages apply);
// read_system / write_system: the engine's system files.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <pybind11/stl.h>

#include "cli/app/requests.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/mat_io.hpp"
#include "iqc/analysis.hpp"
#include "iqc/problem_file.hpp"
#include "python/bindings.hpp"
#include "python/convert.hpp"

namespace hale::python {
namespace {

// A folder removed when the call ends, for the files of an analysis given as arrays.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "hale-python-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr)
      throw InputError(pattern + ": cannot make a temporary folder");
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A numpy array of rank 1 to 3 in MATLAB's layout; rank 3 is (pages, rows, cols) as returned by
// the module, stored rows x cols x pages.
MatArray mat_array(const py::handle& value, const std::string& name) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) {
    PyErr_Clear();
    throw InputError("system", name, py::str(py::type::of(value)).cast<std::string>(),
                     "a numeric array");
  }
  MatArray out;
  if (a.ndim() == 0 || a.ndim() > 3)
    throw InputError("system", name, std::to_string(a.ndim()) + " dimensions",
                     "1, 2 or 3 dimensions");
  const auto n = [&](py::ssize_t k) { return static_cast<std::size_t>(a.shape(k)); };
  if (a.ndim() == 1) {
    out.dims = {1, n(0)};
    for (py::ssize_t i = 0; i < a.shape(0); ++i) out.values.push_back(a.data()[i]);
  } else if (a.ndim() == 2) {
    out.dims = {n(0), n(1)};
    for (py::ssize_t j = 0; j < a.shape(1); ++j)
      for (py::ssize_t i = 0; i < a.shape(0); ++i)
        out.values.push_back(a.data()[i * a.shape(1) + j]);
  } else {
    out.dims = {n(1), n(2), n(0)};
    for (py::ssize_t k = 0; k < a.shape(0); ++k)
      for (py::ssize_t j = 0; j < a.shape(2); ++j)
        for (py::ssize_t i = 0; i < a.shape(1); ++i)
          out.values.push_back(a.data()[(k * a.shape(1) + i) * a.shape(2) + j]);
  }
  return out;
}

// {t or time_s, A, B, C, D, and optional state_names, input_names, output_names} as a .mat file.
void write_system_arrays(const std::string& path, const py::dict& system) {
  MatContents mat;
  const char* time_key = system.contains("t") ? "t" : "time_s";
  if (!system.contains(time_key))
    throw InputError("system", "t", "<missing>", "the time grid t (or time_s)");
  mat.arrays["t"] = mat_array(system[time_key], "t");
  for (const char* key : {"A", "B", "C", "D"}) {
    if (!system.contains(key)) throw InputError("system", key, "<missing>", "an array");
    mat.arrays[key] = mat_array(system[key], key);
  }
  for (const char* key : {"state_names", "input_names", "output_names"})
    if (system.contains(key)) mat.strings[key] = system[key].cast<std::vector<std::string>>();
  write_mat_file(path, mat);
}

py::dict iqc(const py::object& problem, const py::object& system, const py::object& overrides,
             const py::object& bound, const py::object& threads, bool worst_case, bool nominal) {
  // Plain values, not std::optional (GCC 12 reports them as maybe uninitialised).
  const bool has_bound = !bound.is_none(), has_threads = !threads.is_none();
  const double b = has_bound ? bound.cast<double>() : 0.0;
  const int k = has_threads ? threads.cast<int>() : 0;
  if (has_bound) iqc::check_uncertainty_bound(b, "--bound");
  if (has_bound && nominal)
    throw InputError("iqc", "nominal", "True", "no bound (nominal analyses Delta = 0)");
  if (has_threads) iqc::check_threads_option(k, "--threads");
  Overrides items = to_overrides(overrides);
  std::optional<TemporaryFolder> folder;
  std::string problem_file;
  bool problem_is_file = true;  // false: a dict written into the temporary folder
  if (system.is_none()) {
    if (problem.is_none() || py::isinstance<py::dict>(problem))
      throw InputError("iqc", "problem", "",
                       "a problem file, or a system of arrays with the problem's keys");
    problem_file = to_path(problem);
  } else {
    if (!py::isinstance<py::dict>(system))
      throw InputError("iqc", "system", "", "a dict of arrays t, A, B, C, D");
    folder.emplace();
    const std::string system_file = folder->path() + "/system.mat";
    write_system_arrays(system_file, system.cast<py::dict>());
    if (py::isinstance<py::dict>(problem)) {
      // The keys of a problem file (docs/iqc-problem-format.md) but `system`; JSON is YAML.
      py::dict keys = problem.attr("copy")();  // the caller's dict stays as it was
      keys["system"] = "system.mat";
      problem_file = folder->path() + "/problem.yaml";
      problem_is_file = false;
      std::ofstream(problem_file) << to_json_text(keys) << "\n";
    } else if (!problem.is_none()) {
      // A problem file with its system replaced by the arrays.
      problem_file = to_path(problem);
      items.insert(items.begin(), parse_override("system=" + system_file));
    } else {
      throw InputError("iqc", "problem", "",
                       "the problem's keys (channels, horizon_s, ...) or a problem file");
    }
  }
  iqc::AnalysisProblem p;
  iqc::AnalysisResult r;
  std::optional<app::WorstCaseTable> table;
  nlohmann::json record;
  {
    py::gil_scoped_release release;
    const InterruptGuard guard;  // Ctrl-C stops the search (no bound) and raises below
    InterruptGuard::reset();
    iqc::LoadedProblem loaded = iqc::load_problem(problem_file, items);
    p = std::move(loaded.problem);
    if (has_threads) p.settings.optimizer.threads = k;
    if (has_bound) app::set_uncertainty_bound(p, problem_file, b);
    if (nominal) p = iqc::nominal_part(p);  // as hale iqc --nominal
    r = iqc::analyse(p);
    record = iqc::to_json(r, p);
    if (worst_case && r.feasible) table = app::worst_case_table(p, r);
  }
  raise_if_interrupted("IQC analysis interrupted (no bound)");
  raise_pending_signals();
  py::dict out = to_python(record);
  if (problem_is_file) {
    out["problem"] = problem_file;
  } else {
    out["problem"] = py::none();
  }
  if (table) {
    py::dict w;
    w["names"] =
        to_list(std::vector<std::string>(table->columns.begin() + 1, table->columns.end()));
    w["time_s"] = to_array(Eigen::VectorXd(table->values.col(0)));
    w["values"] = to_array(Eigen::MatrixXd(table->values.rightCols(table->values.cols() - 1)));
    out["worst_case"] = w;
  } else {
    out["worst_case"] = py::none();
  }
  return out;
}

}  // namespace

void bind_iqc(py::module_& m) {
  m.def("iqc", &iqc, py::arg("problem") = py::none(), py::arg("system") = py::none(),
        py::arg("overrides") = py::none(), py::arg("bound") = py::none(),
        py::arg("threads") = py::none(), py::arg("worst_case") = true, py::arg("nominal") = false,
        "The finite-horizon IQC analysis of `hale iqc --json`: problem is a problem file, or with "
        "system (a "
        "dict of arrays t, A, B, C, D as (N, rows, cols)) a dict of the problem file's keys. "
        "Returns the JSON "
        "record (feasible, bound, gamma, reason, ...) and worst_case {names, time_s, values}; "
        "nominal=True: Delta = 0 (hale iqc --nominal).");
  m.def(
      "read_system",
      [](const py::object& path) {
        const std::string file = to_path(path);
        iqc::LtvSystem s;
        {
          py::gil_scoped_release release;
          s = iqc::read_system_file(file);
        }
        return system_dict(s);
      },
      py::arg("path"),
      "An LTV system file (.mat: t, A, B, C, D, names) as arrays, as the IQC engine reads it.");
  m.def(
      "write_system",
      [](const py::object& path, const py::dict& system) {
        const std::string file = to_path(path);
        check_output_file(file);
        write_system_arrays(file, system);
      },
      py::arg("path"), py::arg("system"),
      "Writes a dict of arrays t, A, B, C, D (and names) as a .mat system file.");
}

}  // namespace hale::python
