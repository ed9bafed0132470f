#pragma once
// hale study: the takeoff analysis of the reference paper (Sec. IV) end to end, in seven steps that
// each keep their outputs in their own folder of the study directory and record themselves in
// <step>/step.json when finished, so that --resume continues from the last finished step:
//   1-nominal      the nominal takeoff (no wind, no uncertainty, no sensor noise)
//   2-linearize    the LTV model along it and the Fig. 6 interconnection (hale linearize)
//   3-bounds       the IQC bound at the design margin and the sweep over b (Fig. 7)
//   4-horizons     bounds over final times T after release: the envelope (Fig. 9b)
//   5-worst-case   the worst-case wind at a small b replayed in the nonlinear simulation (Fig. 8)
//   6-montecarlo   the campaign, its CDF against the bound (Fig. 9a) and dh(t) against the envelope
//   7-lower-bounds the worst-case search in the nonlinear simulation beside the bounds (Fig. 7)
// then the claims, the figures (scripts/plot-study.py) and report.md.
#include <ostream>
#include <string>

#include "cli/study/study_config.hpp"

namespace hale::study {

struct StudyOptions {
  std::string out_dir;
  bool resume = false;
  bool figures = true;
  bool quiet = false;
  int threads = 0;  // 0: the study file's iqc.threads, then all cores
};

// Runs (or continues) the study. Returns 0 when every claim holds, 1 when a claim fails or a
// step cannot produce its result (named in report.md and on `log`); bad input throws InputError.
int run_study(const StudyConfig& config, const StudyOptions& options, std::ostream& log);

}  // namespace hale::study
