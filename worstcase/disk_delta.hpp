#pragma once
// The uncertainty realisations the search flies: the elevator disk's Delta, a stable LTI SISO
// system with ||Delta||_inf <= b < 1 (paper Fig. 6), as a static gain or a first-order all-pass
// g (s - a) / (s + a); and the plant of an IQC problem closed with one such Delta.
#include <Eigen/Core>

#include <string>

#include "iqc/analysis.hpp"
#include "iqc/ltv_system.hpp"

namespace hale::worstcase {

struct DiskDelta {
  bool all_pass = false;
  double value = 0.0;       // static: delta; all-pass: g. |value| = ||Delta||_inf
  double pole_radps = 1.0;  // all-pass: a > 0
  [[nodiscard]] double norm() const;
  [[nodiscard]] std::string describe() const;  // "static 0.3", "all-pass -0.4 (s - 2)/(s + 2)"
};

// Delta as a state-space sample (0 or 1 state): all-pass A = -a, B = 1, C = -2 a g, D = g.
iqc::StateSpaceSample delta_state_space(const DiskDelta& delta);

// The plant of `problem` (inputs [w; d], outputs [v; e], one w and one v) closed with
// w = Delta v: an LTV system d -> e on the plant's grid (Delta's state appended). False when the
// loop is not well posed (1 - D_vw D_Delta = 0 at a grid point).
bool close_with_delta(const iqc::AnalysisProblem& problem, const DiskDelta& delta,
                      iqc::LtvSystem& closed);

}  // namespace hale::worstcase
