#pragma once
// Compiled replacements for the operations of a SUNDIALS serial N_Vector. The distribution's
// SUNDIALS libraries are built without optimisation, and their vector kernels (norms, linear
// sums, the fused linear combinations of the BDF predictor and corrector) took about 45 % of a
// Riccati solve of 196 unknowns (docs/iqc.md, Measurements). The replacements compute the same
// quantities; sums are accumulated in four interleaved partial sums, so the last bits differ
// from SUNDIALS' loops (the results are still deterministic). The simulator's integrator uses
// common/serial_nvector_ops.hpp instead, which keeps SUNDIALS' bits for the operations it needs.
#include <nvector/nvector_serial.h>

namespace hale::iqc {

// Replaces the operations of v (clones made from it afterwards inherit them).
void use_fast_serial_ops(N_Vector v);

}  // namespace hale::iqc
