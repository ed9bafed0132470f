#pragma once
// Conversions between the libraries' types and Python: overrides from a dict, JSON records to
// Python objects, Eigen and std::vector to numpy arrays. Shared by every bind_*.cpp.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <string>
#include <vector>

#include "common/yaml_access.hpp"
#include "iqc/ltv_system.hpp"

namespace hale::python {

namespace py = pybind11;

// {"aircraft.uncertainty.cm_q_factor": 0.85, ...} (or a list of "key.path=value" strings) as the
// overrides of repeated --set options, parsed by the same parse_override: a str value is taken as
// written, bool as true/false, a number by its shortest round-trip text, a list or dict as JSON
// (YAML flow style). None: no overrides.
Overrides to_overrides(const py::handle& overrides);

// A JSON record as dicts, lists, floats, ints, str and None (through Python's json module, which
// reads back every double exactly).
py::object to_python(const nlohmann::json& value);
py::object to_python(const nlohmann::ordered_json& value);
// A Python object of those types as JSON text.
std::string to_json_text(const py::handle& value);

py::array_t<double> to_array(const std::vector<double>& values);
py::array_t<double> to_array(const Eigen::MatrixXd& matrix);  // rows x cols, C order
py::array_t<double> to_array(const Eigen::VectorXd& vector);
// One matrix per grid point, stacked into an array of shape (points, rows, cols).
py::array_t<double> to_pages(const std::vector<Eigen::MatrixXd>& pages);
py::list to_list(const std::vector<std::string>& names);

// An LTV system as {time_s (N), A (N, nx, nx), B, C, D, state_names, input_names, output_names}.
py::dict system_dict(const iqc::LtvSystem& system);

// The unit of a channel from its name's suffix ("altitude_m": "m", "veas_mps": "m/s"); "" for a
// name without a unit suffix (throttle, wing_cl, eta1: dimensionless).
std::string channel_unit(const std::string& name);

// A path given as str or os.PathLike.
std::string to_path(const py::handle& path);

// After a call that ran with the GIL released: a Ctrl-C that Python's handler recorded meanwhile
// becomes KeyboardInterrupt now.
void raise_pending_signals();

// After a call that ran under an InterruptGuard (common/interrupt.hpp): if Ctrl-C raised its
// flag, the flag is cleared and KeyboardInterrupt(message) is raised.
void raise_if_interrupted(const std::string& message);

}  // namespace hale::python
