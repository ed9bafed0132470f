// The study's nesting of the sweep's bounds (cli/study/study_steps.hpp, nest_bounds) on the
// 20-state example (data/iqc/example_ltv20.yaml): the uncertainty sets grow with b, so a
// multiplier feasible at a larger b is feasible at a smaller one with a bound no larger
// (Theorem 1 holds for every Delta of the smaller set). A record whose bound was raised above its
// larger neighbour's (what an optimiser stopped short of the optimum leaves) gets the
// neighbour's multiplier, verified at its own b by a second, independent analysis of that
// multiplier; records already in order are left alone.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "cli/study/study_steps.hpp"
#include "iqc/analysis.hpp"
#include "iqc/problem_file.hpp"

namespace hale::study {
namespace {

iqc::AnalysisProblem example() {
  return iqc::load_problem(std::string(HALE_SOURCE_DIR) + "/data/iqc/example_ltv20.yaml").problem;
}

BoundRecord analysed(const iqc::AnalysisProblem& base, double b) {
  iqc::AnalysisProblem p = base;
  p.uncertainty.set_bound(b);
  const iqc::AnalysisResult r = iqc::analyse(p);
  BoundRecord j;
  j.b = b;
  j.feasible = r.feasible;
  j.gamma = r.gamma;
  j.bound_m = r.bound;
  j.theta = r.theta;
  return j;
}

TEST(NestBounds, ARecordAboveItsLargerNeighbourTakesTheNeighboursMultiplier) {
  // Three analyses of the example (a few seconds each).
  const iqc::AnalysisProblem p = example();
  std::vector<BoundRecord> sweep = {analysed(p, 0.1), analysed(p, 0.2), analysed(p, 0.3)};
  for (const BoundRecord& r : sweep) ASSERT_TRUE(r.feasible) << "b = " << r.b;
  ASSERT_LT(*sweep[1].gamma, *sweep[2].gamma);
  // The middle record as an optimiser stopped early would leave it: above b = 0.3's bound.
  const std::vector<BoundRecord> kept = sweep;
  sweep[1].gamma = *sweep[2].gamma * 1.05;
  sweep[1].bound_m = *sweep[1].gamma * p.disturbance_norm;
  std::ostringstream log;
  nest_bounds(p, sweep, log);
  // The second method: b = 0.3's multiplier analysed at b = 0.2 on its own.
  iqc::AnalysisProblem at_02 = p;
  at_02.uncertainty.set_bound(0.2);
  const iqc::AnalysisResult direct = iqc::analyse_multiplier(at_02, *kept[2].theta, *kept[2].gamma);
  ASSERT_TRUE(direct.feasible);
  EXPECT_LE(direct.gamma, *kept[2].gamma * (1.0 + 1e-5)) << "nested sets: no larger bound";
  ASSERT_TRUE(sweep[1].feasible);
  EXPECT_EQ(*sweep[1].gamma, direct.gamma);
  EXPECT_EQ(*sweep[1].theta, *kept[2].theta);
  EXPECT_FALSE(sweep[1].optimised);
  EXPECT_NE(log.str().find("b = 0.2"), std::string::npos) << log.str();
  // The others were in order and stay as they were, and so does a sweep already in order.
  EXPECT_EQ(*sweep[0].gamma, *kept[0].gamma);
  EXPECT_TRUE(sweep[0].optimised);
  EXPECT_EQ(*sweep[2].gamma, *kept[2].gamma);
  std::vector<BoundRecord> in_order = kept;
  std::ostringstream quiet;
  nest_bounds(p, in_order, quiet);
  for (std::size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(*in_order[k].gamma, *kept[k].gamma);
  EXPECT_TRUE(quiet.str().empty());
}

}  // namespace
}  // namespace hale::study
