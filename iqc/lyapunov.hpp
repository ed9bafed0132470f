#pragma once
// Bartels-Stewart solution of the Lyapunov-type equation (K + s I)' E + E (K + s I) = C for one
// fixed K and any shift s: the real Schur form K = U T U' (LAPACK dgees) is computed once, then
// each solve costs two similarity transforms and one quasi-triangular solve by 1x1 and 2x2 blocks
// (here rather than LAPACK dtrsyl, whose reference build spent most of its time in scaling and
// safeguards for these small blocks). This is the exact Newton solve of a Riccati or Lyapunov
// differential equation, whose Jacobian is E -> K'E + EK.
#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace hale::iqc {

class LyapunovSolver {
 public:
  // LU factors of one block equation of the quasi-triangular solve (at most 4 x 4).
  struct BlockLu {
    double lu[4][4];
    int perm[4];
    int m = 0, p = 0, q = 0;
  };
  // Returns false if the Schur decomposition fails (non-finite K).
  bool factor(const Eigen::MatrixXd& K);
  // Solves for E; returns false if the shifted equation is (numerically) singular.
  bool solve(double shift, const Eigen::MatrixXd& C, Eigen::MatrixXd& E);
  // The same for symmetric C (only its upper triangle is read); E is exactly symmetric. About
  // half the work of solve(). Above kBlockedSize states the quasi-triangular solve is blocked
  // recursively; up to it (the IQC engine's reduced problems) it is the unblocked one.
  bool solve_symmetric(double shift, const Eigen::MatrixXd& C, Eigen::MatrixXd& E);

  static constexpr int kBlockedSize = 48;

 private:
  [[nodiscard]] std::size_t pair_index(std::size_t bi, std::size_t bj) const;
  [[nodiscard]] std::size_t split_block(std::size_t b0, std::size_t b1) const;
  void solve_symmetric_blocks(std::size_t b0, std::size_t b1);
  void solve_sylvester_blocks(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1);
  void solve_block(std::size_t bi, std::size_t bj, int row_from, int col_from);
  void symmetric_base(std::size_t b0, std::size_t b1);
  void sylvester_base(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1);

  Eigen::MatrixXd U_, T_, work_, rhs_, X_;
  Eigen::MatrixXd sylvester_work_;  // T_12' X_12 of a recursive split
  Eigen::VectorXd lapack_work_;
  std::vector<int> block_start_;   // first index of each diagonal block of T, then n
  std::vector<BlockLu> block_lu_;  // symmetric solve: factors of the blocks (i, j >= i)
  double cached_shift_ = 0.0;      // the shift of block_lu_
};

}  // namespace hale::iqc
