#pragma once
// The parts of the module, one per group of verbs.
#include <pybind11/pybind11.h>

namespace hale::python {

void bind_sim(pybind11::module_& m);     // load_scenario, simulate, trim, modes
void bind_mc(pybind11::module_& m);      // monte_carlo
void bind_linear(pybind11::module_& m);  // linearize, margins
void bind_iqc(pybind11::module_& m);     // iqc, read_system
void bind_study(pybind11::module_& m);   // study

}  // namespace hale::python
