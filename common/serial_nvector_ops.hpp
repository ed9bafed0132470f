#pragma once
// Optimised copies of the hot operations of a SUNDIALS serial N_Vector that compute the same bits.
// The distribution's SUNDIALS libraries are built without optimisation, and their vector kernels
// (the linear combinations of the Runge-Kutta stages, the error norm) took about a quarter of an
// unsteady-aerodynamics takeoff (300 states). These replacements do the same floating-point
// operations in the same order as SUNDIALS 6.4's own loops (and as its fallback for the linear
// combination, which the serial vector leaves unset), so a run's results do not change; iqc's
// kernels (iqc/fast_nvector.hpp) reorder the sums instead and differ in the last bits.
#include <nvector/nvector_serial.h>

namespace hale {

// Replaces the operations of v (clones made from it afterwards inherit them).
void use_compiled_serial_ops(N_Vector v);

}  // namespace hale
