// The Python module `hale` (docs/python.md): thin bindings over the toolkit's libraries, numpy in
// and out. Each function calls the library code its `hale` verb calls; bad input raises
// hale.InputError (a ValueError) with the verb's message, a numerical failure is a returned status.
#include <pybind11/pybind11.h>

#include "common/error.hpp"
#include "python/bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(hale, m) {
  m.doc() =
      "HALE takeoff safety toolkit: simulation, Monte-Carlo, linearisation, IQC bounds "
      "(docs/python.md)";
  m.attr("__version__") = HALE_VERSION;
  // Kept alive by the module; the translator below fills in file and key.
  static py::exception<hale::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() =
      "Bad input: the message names the file (or option), the key path, the value and what was "
      "expected "
      "(the same text as the hale CLI). Attributes: file, key.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hale::InputError& e) {
      // py::exception's own call operator sets the error; call the type to make an instance.
      py::object error = py::reinterpret_borrow<py::object>(input_error.ptr())(e.what());
      error.attr("file") = e.file();
      error.attr("key") = e.key();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    }
  });
  hale::python::bind_sim(m);
  hale::python::bind_mc(m);
  hale::python::bind_linear(m);
  hale::python::bind_iqc(m);
  hale::python::bind_study(m);
}
