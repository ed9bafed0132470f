// Blocks with a fixed bound (the parameter channels hale linearize writes beside the disk): a
// sweep's set_bound leaves them, and without_blocks takes a block out exactly as Delta = 0 does -
// its w columns and v rows dropped, the rest of the plant and the names untouched - checked
// against the plant assembled by hand without those channels.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "iqc/analysis.hpp"
#include "iqc/multiplier.hpp"

namespace hale::iqc {
namespace {

// A 2-state LTI plant with inputs [w1, w2, d] and outputs [v1, v2, e], every entry distinct.
AnalysisProblem two_block_problem() {
  StateSpaceSample s;
  s.A = (Eigen::Matrix2d() << -1.0, 0.3, -0.2, -2.0).finished();
  s.B = (Eigen::Matrix<double, 2, 3>() << 0.1, 0.2, 1.0, 0.3, 0.4, 0.5).finished();
  s.C = (Eigen::Matrix<double, 3, 2>() << 0.6, 0.7, 0.8, 0.9, 1.0, 1.1).finished();
  s.D = (Eigen::Matrix3d() << 0.0, 0.01, 0.02, 0.03, 0.0, 0.04, 0.0, 0.0, 0.0).finished();
  AnalysisProblem p;
  p.plant = LtvSystem({0.0}, {s});
  p.plant.input_names = {"w_disk", "w_k", "d"};
  p.plant.output_names = {"v_disk", "v_k", "e"};
  p.plant.state_names = {"x1", "x2"};
  p.nw = 2;
  p.nv = 2;
  p.horizon = {0.0, 2.0};
  PdParameterisation pd;
  p.uncertainty.add(make_dynamic_lti_block(1, 1, 0.3, BasisKind::kAllPass, 1, -1.0, pd));
  auto fixed = make_static_real_block(1, 1.0, BasisKind::kAllPass, 1, -1.0, pd, 2.0);
  fixed->fix_bound();
  p.uncertainty.add(std::move(fixed));
  return p;
}

TEST(FixedBound, SetBoundChangesOnlyTheBlocksThatAreNotFixed) {
  AnalysisProblem p = two_block_problem();
  ASSERT_TRUE(p.uncertainty.has_settable_bound());
  EXPECT_EQ(p.uncertainty.set_bound(0.7), 1);
  EXPECT_EQ(p.uncertainty.blocks()[0]->bound(), 0.7);
  EXPECT_EQ(p.uncertainty.blocks()[1]->bound(), 1.0);
  EXPECT_EQ(fixed_bound_blocks(p), std::vector<std::size_t>{1});
  const nlohmann::json described =
      p.uncertainty.describe(std::vector<double>(p.uncertainty.num_parameters(), 0.0));
  EXPECT_FALSE(described[0].contains("fixed_bound"));
  EXPECT_TRUE(described[1]["fixed_bound"].get<bool>());
}

TEST(FixedBound, WithoutBlocksDropsExactlyTheirChannels) {
  const AnalysisProblem p = two_block_problem();
  const AnalysisProblem q = without_blocks(p, {1});
  const StateSpaceSample& s = p.plant.samples().front();
  const StateSpaceSample& t = q.plant.samples().front();
  ASSERT_EQ(q.nw, 1);
  ASSERT_EQ(q.nv, 1);
  ASSERT_EQ(q.uncertainty.blocks().size(), 1u);
  EXPECT_EQ(q.uncertainty.blocks()[0]->class_name(), "dynamic_lti");
  // Inputs [w_disk, d] = columns 0 and 2, outputs [v_disk, e] = rows 0 and 2.
  EXPECT_EQ(t.A, s.A);
  ASSERT_EQ(t.B.cols(), 2);
  EXPECT_EQ(t.B.col(0), s.B.col(0));
  EXPECT_EQ(t.B.col(1), s.B.col(2));
  ASSERT_EQ(t.C.rows(), 2);
  EXPECT_EQ(t.C.row(0), s.C.row(0));
  EXPECT_EQ(t.C.row(1), s.C.row(2));
  EXPECT_EQ(t.D(0, 0), s.D(0, 0));
  EXPECT_EQ(t.D(0, 1), s.D(0, 2));
  EXPECT_EQ(t.D(1, 0), s.D(2, 0));
  EXPECT_EQ(t.D(1, 1), s.D(2, 2));
  EXPECT_EQ(q.plant.input_names, (std::vector<std::string>{"w_disk", "d"}));
  EXPECT_EQ(q.plant.output_names, (std::vector<std::string>{"v_disk", "e"}));
  EXPECT_EQ(q.plant.state_names, p.plant.state_names);
  // Taking out the disk instead keeps the parameter block on the other channels.
  const AnalysisProblem r = without_blocks(p, {0});
  EXPECT_EQ(r.plant.input_names, (std::vector<std::string>{"w_k", "d"}));
  EXPECT_EQ(r.uncertainty.blocks()[0]->class_name(), "static_real");
  EXPECT_TRUE(r.uncertainty.blocks()[0]->bound_is_fixed());
  // Both blocks out: the nominal problem d -> e, whose gain is the analysis' nominal gain.
  const AnalysisProblem n = without_blocks(p, {0, 1});
  EXPECT_EQ(n.nw, 0);
  EXPECT_TRUE(n.uncertainty.empty());
  // The nominal problem's gamma is bisected to final_rel_tol (1e-5) from above the Gramian value.
  const double gramian = analyse(p).nominal_gamma, bisected = analyse(n).gamma;
  EXPECT_GE(bisected, gramian * (1.0 - 1e-9));
  EXPECT_LE(bisected, gramian * (1.0 + 2e-5));
}

}  // namespace
}  // namespace hale::iqc
