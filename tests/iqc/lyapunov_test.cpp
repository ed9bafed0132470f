// The Bartels-Stewart solver of iqc/lyapunov.hpp, (K + sI)' E + E (K + sI) = C, against an
// independent dense solve of the same linear equation in Kronecker form,
//   (I (x) K' + K' (x) I + 2 s I) vec(E) = vec(C)      (column-major vec),
// by partial-pivoting LU (no Schur form, no block recursion). With K = A' this is the brief's
// (kron(I, A) + kron(A, I)) vec(X) = -vec(Q) for A X + X A' = -Q. Matrices are drawn from the
// project's seeded generator: dense stable ones (complex pairs, so 2x2 Schur blocks), non-normal
// ones (an upper triangle twice the diagonal, in random orthonormal coordinates), nearly
// defective ones (a Jordan block perturbed by 1e-6 in its corner) and exactly defective ones, at
// sizes 1 to 16 and shifts 0, positive and negative.
// Both solves are backward stable (relative residual ~1e-16, asserted below 1e-13), so they
// agree to about eps times the condition number kappa of the Kronecker operator (estimated by
// the LU's rcond): asserted to 1e-10 where that bound is below 1e-10 (every dense case, 52 of
// the 63 others), to kConditionSlack eps kappa elsewhere (the larger non-normal and Jordan
// cases, kappa up to 4e8; measured differences up to 1e-9 there).
// The symmetric solve must read only the upper triangle of C and return an exactly symmetric E.
#include "iqc/lyapunov.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <unsupported/Eigen/KroneckerProduct>

#include "common/random.hpp"
#include "tests/support/random_matrices.hpp"

namespace hale::iqc {
namespace {

using hale::testing::gaussian;

constexpr double kResidualTol = 1e-13;   // relative residual (backward error) of the solver
constexpr double kAgreementTol = 1e-10;  // relative difference to the Kronecker solve
// Forward error of two backward-stable solves, in units of eps kappa_1 (kappa_2 <= N kappa_1 for
// an N x N operator, N = n^2 <= 256; measured up to 16).
constexpr double kConditionSlack = 256.0;

enum class Kind { kDense, kNonNormal, kNearlyDefective, kDefective };

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kDense:
      return "dense";
    case Kind::kNonNormal:
      return "non-normal";
    case Kind::kNearlyDefective:
      return "nearly defective";
    case Kind::kDefective:
      return "defective";
  }
  return "";
}

Eigen::MatrixXd random_orthogonal(RandomEngine& rng, Eigen::Index n) {
  return Eigen::HouseholderQR<Eigen::MatrixXd>(gaussian(rng, n, n)).householderQ();
}

Eigen::MatrixXd make_matrix(Kind kind, int n, RandomEngine& rng) {
  const Eigen::MatrixXd Q = random_orthogonal(rng, n);
  Eigen::MatrixXd K;
  switch (kind) {
    case Kind::kDense: {
      // Random dense matrix shifted so that every eigenvalue has real part <= -0.5.
      K = gaussian(rng, n, n) / std::sqrt(static_cast<double>(n));
      const double max_real = K.eigenvalues().real().maxCoeff();
      K.diagonal().array() -= max_real + 0.5;
      break;
    }
    case Kind::kNonNormal: {
      // Q T Q' with T upper triangular: eigenvalues -0.5..-3.5, strict upper part of twice that
      // size (departure from normality 5 to 15 times the norm of the eigenvalues at n = 5..16).
      Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) {
        T(i, i) = -0.5 - 3.0 * uniform01(rng);
        for (int j = i + 1; j < n; ++j) T(i, j) = 2.0 * standard_normal(rng);
      }
      K = Q * T * Q.transpose();
      break;
    }
    case Kind::kNearlyDefective:
    case Kind::kDefective: {
      // A Jordan block of eigenvalue -1 (perturbed in its corner: eigenvalues on a circle of
      // radius 1e-6^(1/n) around -1), in random orthonormal coordinates.
      Eigen::MatrixXd J = -Eigen::MatrixXd::Identity(n, n);
      for (int i = 0; i + 1 < n; ++i) J(i, i + 1) = 1.0;
      if (kind == Kind::kNearlyDefective && n > 1) J(n - 1, 0) = 1e-6;
      K = Q * J * Q.transpose();
      break;
    }
  }
  return K;
}

// The Kronecker solve, independent of the library, and the reciprocal condition number of the
// operator (1-norm estimate).
struct KroneckerSolution {
  Eigen::MatrixXd E;
  double rcond = 0.0;
};
KroneckerSolution kronecker_solve(const Eigen::MatrixXd& K, double shift,
                                  const Eigen::MatrixXd& C) {
  const Eigen::Index n = K.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Kt = K.transpose();
  Eigen::MatrixXd L = Eigen::kroneckerProduct(I, Kt).eval() + Eigen::kroneckerProduct(Kt, I).eval();
  L.diagonal().array() += 2.0 * shift;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(L);
  const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(C.data(), n * n);
  const Eigen::VectorXd e = lu.solve(c);
  return {Eigen::Map<const Eigen::MatrixXd>(e.data(), n, n), lu.rcond()};
}

double relative_residual(const Eigen::MatrixXd& K, double shift, const Eigen::MatrixXd& C,
                         const Eigen::MatrixXd& E) {
  const Eigen::MatrixXd Ks = K + shift * Eigen::MatrixXd::Identity(K.rows(), K.cols());
  const Eigen::MatrixXd R = Ks.transpose() * E + E * Ks - C;
  return R.norm() / (2.0 * Ks.norm() * E.norm() + C.norm());
}

struct Measured {
  double residual = 0.0;
  double agreement = 0.0;
  double kappa = 0.0;
  double error_per_kappa = 0.0;  // agreement / (eps kappa)
  int cases = 0, at_1e10 = 0;
};

// The test program is built with OpenMP and without EIGEN_DONT_PARALLELIZE (which hale_iqc sets
// for itself only): Eigen would split the LU products of the 256 x 256 Kronecker operators over
// an OpenMP team, which on a loaded machine costs more than it saves. One thread here, restored
// afterwards.
class EigenSingleThread {
 public:
  EigenSingleThread() : saved_(Eigen::nbThreads()) { Eigen::setNbThreads(1); }
  ~EigenSingleThread() { Eigen::setNbThreads(saved_); }
  EigenSingleThread(const EigenSingleThread&) = delete;
  EigenSingleThread& operator=(const EigenSingleThread&) = delete;

 private:
  int saved_;
};

TEST(LyapunovSolver, AgreesWithTheDenseKroneckerSolve) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const EigenSingleThread single_thread;
  RandomEngine rng = make_engine(20240611, 0, RandomStream::kSampling);
  Measured worst[4];
  for (Kind kind : {Kind::kDense, Kind::kNonNormal, Kind::kNearlyDefective, Kind::kDefective})
    for (int n : {1, 2, 3, 5, 8, 12, 16})
      for (double shift : {0.0, 0.37, -25.0}) {
        const Eigen::MatrixXd K = make_matrix(kind, n, rng);
        const Eigen::MatrixXd C = gaussian(rng, n, n);  // general (unsymmetric) right-hand side
        const Eigen::MatrixXd G = gaussian(rng, n, n);
        const Eigen::MatrixXd Q = -(G * G.transpose());  // symmetric, as -Q of A X + X A' = -Q
        LyapunovSolver solver;
        ASSERT_TRUE(solver.factor(K)) << kind_name(kind) << " n=" << n;
        const std::string what = std::string(kind_name(kind)) + " n=" + std::to_string(n) +
                                 " s=" + std::to_string(shift);
        Eigen::MatrixXd E, S;
        ASSERT_TRUE(solver.solve(shift, C, E)) << what;
        ASSERT_TRUE(solver.solve_symmetric(shift, Q, S)) << what;
        const KroneckerSolution e_ref = kronecker_solve(K, shift, C);
        const KroneckerSolution s_ref = kronecker_solve(K, shift, Q);
        const double res =
            std::max(relative_residual(K, shift, C, E), relative_residual(K, shift, Q, S));
        const double agr =
            std::max((E - e_ref.E).norm() / e_ref.E.norm(), (S - s_ref.E).norm() / s_ref.E.norm());
        const double kappa = 1.0 / e_ref.rcond;
        const double tol = std::max(kAgreementTol, kConditionSlack * kEps * kappa);
        EXPECT_LT(res, kResidualTol) << what;
        EXPECT_LT(agr, tol) << what << " kappa " << kappa;
        if (kind == Kind::kDense) {
          EXPECT_LT(agr, kAgreementTol) << what;
        }
        EXPECT_TRUE(S == S.transpose())
            << what << ": solve_symmetric returns an exactly symmetric E";
        auto& w = worst[static_cast<int>(kind)];
        w.residual = std::max(w.residual, res);
        w.agreement = std::max(w.agreement, agr);
        w.kappa = std::max(w.kappa, kappa);
        w.error_per_kappa = std::max(w.error_per_kappa, agr / (kEps * kappa));
        ++w.cases;
        if (tol == kAgreementTol) ++w.at_1e10;
      }
  for (Kind kind : {Kind::kDense, Kind::kNonNormal, Kind::kNearlyDefective, Kind::kDefective}) {
    const auto& w = worst[static_cast<int>(kind)];
    std::printf(
        "[ measured ] %-16s residual <= %.1e, difference <= %.1e, kappa <= %.1e, "
        "difference <= %.2f eps kappa, %d of %d cases held to 1e-10\n",
        kind_name(kind), w.residual, w.agreement, w.kappa, w.error_per_kappa, w.at_1e10, w.cases);
    EXPECT_EQ(w.cases, 7 * 3);
  }
  EXPECT_EQ(worst[static_cast<int>(Kind::kDense)].at_1e10, 21);
}

TEST(LyapunovSolver, SymmetricSolveReadsOnlyTheUpperTriangle) {
  RandomEngine rng = make_engine(7, 1, RandomStream::kSampling);
  const int n = 9;
  const Eigen::MatrixXd K = make_matrix(Kind::kDense, n, rng);
  const Eigen::MatrixXd G = gaussian(rng, n, n);
  const Eigen::MatrixXd Q = G + G.transpose();
  Eigen::MatrixXd garbage = Q;
  garbage.triangularView<Eigen::StrictlyLower>() = 1e3 * gaussian(rng, n, n);
  LyapunovSolver solver;
  ASSERT_TRUE(solver.factor(K));
  Eigen::MatrixXd E1, E2;
  ASSERT_TRUE(solver.solve_symmetric(0.2, Q, E1));
  ASSERT_TRUE(solver.solve_symmetric(0.2, garbage, E2));
  EXPECT_TRUE(E1 == E2);
  EXPECT_LT((E1 - kronecker_solve(K, 0.2, Q).E).norm() / E1.norm(), kAgreementTol);
}

// Above kBlockedSize states the symmetric solve is blocked recursively (the products of the
// splits instead of the block-by-block sums). Against the unblocked general solve of the same
// equation (solve(), its own quasi-triangular loop) and the residual, at sizes whose recursion
// splits once, twice and three times, with 2x2 Schur blocks at the splits (dense matrices have
// many complex pairs), non-normal matrices, shifts of both signs; the Kronecker solve of the
// test above is too large here (n^2 = 22500 unknowns at n = 150). Two backward-stable solves
// agree to about eps times the operator's condition number: for the non-normal family that
// grows with n past what 1e-10 allows at n = 150 (measured 2e-8 there, while the residual stays
// below the 1e-13 asserted), so it runs to n = 97.
TEST(LyapunovSolver, BlockedSymmetricSolveAgreesWithTheUnblockedSolve) {
  RandomEngine rng = make_engine(20261218, 3, RandomStream::kSampling);
  for (Kind kind : {Kind::kDense, Kind::kNonNormal})
    for (int n : {LyapunovSolver::kBlockedSize + 1, 97, 150})
      for (double shift : {0.0, 0.37, -25.0}) {
        if (kind == Kind::kNonNormal && n > 97) continue;
        const Eigen::MatrixXd K = make_matrix(kind, n, rng);
        const Eigen::MatrixXd G = gaussian(rng, n, n);
        const Eigen::MatrixXd Q = G * G.transpose();
        LyapunovSolver solver;
        ASSERT_TRUE(solver.factor(K));
        Eigen::MatrixXd E, S;
        ASSERT_TRUE(solver.solve(shift, Q, E));
        ASSERT_TRUE(solver.solve_symmetric(shift, Q, S));
        const std::string what = std::string(kind_name(kind)) + " n=" + std::to_string(n) +
                                 " s=" + std::to_string(shift);
        EXPECT_LT(relative_residual(K, shift, Q, S), kResidualTol) << what;
        EXPECT_LT((S - E).norm() / E.norm(), kAgreementTol) << what;
        EXPECT_TRUE(S == S.transpose()) << what;
      }
}

// A singular shifted equation is reported by the blocked solve too (the pair lies in different
// halves of the split, so only the Sylvester part meets it).
TEST(LyapunovSolver, BlockedSolveReportsASingularShiftedEquation) {
  const int n = 2 * LyapunovSolver::kBlockedSize + 10;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) K(i, i) = -1.0 - 0.01 * i;
  K(n - 1, n - 1) = 1.0 + 0.5;  // -1 + 1.5 + 2 s = 0 at s = -0.25 (states 0 and n - 1)
  LyapunovSolver solver;
  ASSERT_TRUE(solver.factor(K));
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd E;
  EXPECT_FALSE(solver.solve_symmetric(-0.25, C, E));
  ASSERT_TRUE(solver.solve_symmetric(0.1, C, E));
  EXPECT_LT(relative_residual(K, 0.1, C, E), kResidualTol);
}

// The block factors of solve_symmetric are kept for the last shift: a new shift, a new K of the
// same size with the old shift, and the way back must each give the solution of their own equation.
TEST(LyapunovSolver, CachedBlockFactorsFollowShiftAndMatrix) {
  RandomEngine rng = make_engine(11, 2, RandomStream::kSampling);
  const int n = 7;
  const Eigen::MatrixXd K1 = make_matrix(Kind::kDense, n, rng);
  const Eigen::MatrixXd K2 = make_matrix(Kind::kDense, n, rng);
  const Eigen::MatrixXd G = gaussian(rng, n, n);
  const Eigen::MatrixXd Q = G * G.transpose();
  LyapunovSolver solver;
  Eigen::MatrixXd E;
  struct Step {
    const Eigen::MatrixXd* K;
    double shift;
  };
  const Step steps[] = {{&K1, 0.0}, {&K1, 0.0}, {&K1, -3.0}, {&K2, -3.0}, {&K2, 0.0}, {&K1, 0.0}};
  const Eigen::MatrixXd* factored = nullptr;
  for (const Step& s : steps) {
    if (factored != s.K) {
      ASSERT_TRUE(solver.factor(*s.K));
      factored = s.K;
    }
    ASSERT_TRUE(solver.solve_symmetric(s.shift, Q, E));
    const Eigen::MatrixXd ref = kronecker_solve(*s.K, s.shift, Q).E;
    EXPECT_LT((E - ref).norm() / ref.norm(), kAgreementTol) << "shift " << s.shift;
  }
}

// lambda_i + lambda_j + 2 s = 0 for some pair makes the equation singular: reported, not solved.
TEST(LyapunovSolver, SingularShiftedEquationIsReported) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3, 3);
  K.diagonal() << -1.0, 2.0, -4.0;  // -1 + 2 + 2 s = 0 at s = -0.5; 2 + 2 + 2 s = 0 at s = -2
  LyapunovSolver solver;
  ASSERT_TRUE(solver.factor(K));
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(3, 3);
  Eigen::MatrixXd E;
  EXPECT_FALSE(solver.solve(-0.5, C, E));
  EXPECT_FALSE(solver.solve_symmetric(-0.5, C, E));
  EXPECT_FALSE(solver.solve_symmetric(-2.0, C, E));
  // A regular shift of the same K: the diagonal solution C_ii / (2 (lambda_i + s)).
  ASSERT_TRUE(solver.solve_symmetric(3.0, C, E));
  EXPECT_DOUBLE_EQ(E(0, 0), 1.0 / (2.0 * (-1.0 + 3.0)));
  EXPECT_DOUBLE_EQ(E(1, 1), 1.0 / (2.0 * (2.0 + 3.0)));
  EXPECT_DOUBLE_EQ(E(2, 2), 1.0 / (2.0 * (-4.0 + 3.0)));
  EXPECT_EQ(E(0, 1), 0.0);
}

TEST(LyapunovSolver, NonFiniteMatrixIsReported) {
  Eigen::MatrixXd K = -Eigen::MatrixXd::Identity(2, 2);
  K(0, 1) = std::numeric_limits<double>::quiet_NaN();
  LyapunovSolver solver;
  EXPECT_FALSE(solver.factor(K));
}

}  // namespace
}  // namespace hale::iqc
