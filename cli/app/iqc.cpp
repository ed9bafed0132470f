// hale iqc's bound and worst-case table (requests.hpp).
#include "cli/app/requests.hpp"
#include "common/error.hpp"
#include "iqc/problem_file.hpp"

namespace hale::app {

void require_settable_bound(const iqc::AnalysisProblem& problem, const std::string& problem_file) {
  if (!problem.uncertainty.has_settable_bound())
    throw InputError(
        problem_file, "uncertainty", "no block with a bound that is not fixed",
        "a dynamic_lti or static_real block without fixed_bound for --bound / --sweep-bound");
}

void set_uncertainty_bound(iqc::AnalysisProblem& problem, const std::string& problem_file,
                           double bound) {
  iqc::check_uncertainty_bound(bound, "--bound");
  require_settable_bound(problem, problem_file);
  problem.uncertainty.set_bound(bound);
}

WorstCaseTable worst_case_table(const iqc::AnalysisProblem& p, const iqc::AnalysisResult& r) {
  const iqc::Signal sig = iqc::worst_case_disturbance(p, r);
  WorstCaseTable out;
  out.columns = {"time_s"};
  for (int j = 0; j < p.nd(); ++j) {
    const auto k = static_cast<std::size_t>(p.nw + j);
    out.columns.push_back(k < p.plant.input_names.size() ? p.plant.input_names[k]
                                                         : "d" + std::to_string(j + 1));
  }
  out.values.resize(sig.values.rows(), sig.values.cols() + 1);
  for (Eigen::Index i = 0; i < sig.values.rows(); ++i)
    out.values(i, 0) = sig.times_s[static_cast<std::size_t>(i)];
  out.values.rightCols(sig.values.cols()) = sig.values;
  return out;
}

}  // namespace hale::app
