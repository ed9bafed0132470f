#include "python/convert.hpp"

#include <algorithm>
#include <map>

#include "common/error.hpp"
#include "common/interrupt.hpp"

namespace hale::python {

Overrides to_overrides(const py::handle& overrides) {
  Overrides out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [key, item] : py::reinterpret_borrow<py::dict>(overrides)) {
      py::object value = py::reinterpret_borrow<py::object>(item);
      // A numpy scalar (np.float64, np.int64, np.bool_) as the Python number it holds.
      if (!py::isinstance<py::str>(value) && py::hasattr(value, "dtype") &&
          py::hasattr(value, "item"))
        value = value.attr("item")();
      std::string text;
      if (py::isinstance<py::str>(value)) {
        text = value.cast<std::string>();
      } else if (py::isinstance<py::bool_>(value)) {
        text = value.cast<bool>() ? "true" : "false";
      } else if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) {
        text = py::repr(value).cast<std::string>();  // the shortest text that reads back exactly
      } else {
        text = to_json_text(value);
      }
      out.push_back(parse_override(py::str(key).cast<std::string>() + "=" + text));
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides)) {
    out.push_back(parse_override(overrides.cast<std::string>()));
    return out;
  }
  for (const auto& item : overrides)
    out.push_back(parse_override(py::str(item).cast<std::string>()));
  return out;
}

py::object to_python(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

py::object to_python(const nlohmann::ordered_json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

std::string to_json_text(const py::handle& value) {
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

py::array_t<double> to_array(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::array_t<double> to_array(const Eigen::MatrixXd& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto a = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) a(i, j) = m(i, j);
  return out;
}

py::array_t<double> to_array(const Eigen::VectorXd& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

py::array_t<double> to_pages(const std::vector<Eigen::MatrixXd>& pages) {
  const Eigen::Index rows = pages.empty() ? 0 : pages.front().rows();
  const Eigen::Index cols = pages.empty() ? 0 : pages.front().cols();
  py::array_t<double> out({static_cast<py::ssize_t>(pages.size()), static_cast<py::ssize_t>(rows),
                           static_cast<py::ssize_t>(cols)});
  auto a = out.mutable_unchecked<3>();
  for (std::size_t k = 0; k < pages.size(); ++k)
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) a(static_cast<py::ssize_t>(k), i, j) = pages[k](i, j);
  return out;
}

py::list to_list(const std::vector<std::string>& names) {
  py::list out;
  for (const auto& n : names) out.append(n);
  return out;
}

py::dict system_dict(const iqc::LtvSystem& system) {
  const iqc::SystemPages pages = iqc::system_pages(system);
  py::dict out;
  out["time_s"] = to_array(system.time_s());
  out["A"] = to_pages(pages.a);
  out["B"] = to_pages(pages.b);
  out["C"] = to_pages(pages.c);
  out["D"] = to_pages(pages.d);
  out["state_names"] = to_list(system.state_names);
  out["input_names"] = to_list(system.input_names);
  out["output_names"] = to_list(system.output_names);
  return out;
}

std::string channel_unit(const std::string& name) {
  // The suffixes the toolkit's names use (docs/physics.md: SI inside, degrees marked).
  static const std::map<std::string, std::string> kUnits = {
      {"s", "s"},       {"m", "m"},     {"mps", "m/s"},     {"mps2", "m/s^2"}, {"deg", "deg"},
      {"dps", "deg/s"}, {"rad", "rad"}, {"radps", "rad/s"}, {"rps", "rev/s"},  {"n", "N"},
      {"nm", "N m"},    {"w", "W"},     {"pa", "Pa"},       {"hz", "Hz"},      {"kg", "kg"},
      {"g", "g"},       {"m/s", "m/s"}, {"rad/s", "rad/s"}};
  const auto underscore = name.rfind('_');
  if (underscore == std::string::npos) return "";
  const auto it = kUnits.find(name.substr(underscore + 1));
  return it == kUnits.end() ? "" : it->second;
}

std::string to_path(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

void raise_pending_signals() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

void raise_if_interrupted(const std::string& message) {
  if (!interrupt_requested()) return;
  InterruptGuard::reset();
  PyErr_SetString(PyExc_KeyboardInterrupt, message.c_str());
  throw py::error_already_set();
}

}  // namespace hale::python
