#include "iqc/lyapunov.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

extern "C" {
void dgees_(const char* jobvs, const char* sort, int (*select)(const double*, const double*),
            const int* n, double* a, const int* lda, int* sdim, double* wr, double* wi, double* vs,
            const int* ldvs, double* work, const int* lwork, int* bwork, int* info);
}

namespace hale::iqc {
namespace {

// LU factors (partial pivoting) of the Kronecker form (I_q (x) A' + B' (x) I_p + 2 s I) of
// A' X + X B + 2 s X = R for 1x1 or 2x2 blocks A (p x p) and B (q x q), at most 4 x 4. vec index
// of X(a, b) is a + p b.
bool factor_block(const double* A, int lda, int p, const double* B, int ldb, int q, double shift,
                  LyapunovSolver::BlockLu& f) {
  const int m = p * q;
  f.m = m;
  f.p = p;
  f.q = q;
  double(&K)[4][4] = f.lu;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) K[i][j] = 0.0;
  for (int b = 0; b < q; ++b)
    for (int a = 0; a < p; ++a) {
      const int row = a + p * b;
      // (A' X)(a, b) = sum_c A(c, a) X(c, b)
      for (int c = 0; c < p; ++c) K[row][c + p * b] += A[c + lda * a];
      // (X B)(a, b) = sum_d X(a, d) B(d, b)
      for (int d = 0; d < q; ++d) K[row][a + p * d] += B[d + ldb * b];
      K[row][row] += 2.0 * shift;
    }
  for (int col = 0; col < m; ++col) {
    int piv = col;
    for (int r = col + 1; r < m; ++r)
      if (std::abs(K[r][col]) > std::abs(K[piv][col])) piv = r;
    f.perm[col] = piv;
    if (!(std::abs(K[piv][col]) > 0.0)) return false;
    if (piv != col)
      for (int k = 0; k < m; ++k) std::swap(K[piv][k], K[col][k]);
    for (int r = col + 1; r < m; ++r) {
      K[r][col] /= K[col][col];
      for (int k = col + 1; k < m; ++k) K[r][k] -= K[r][col] * K[col][k];
    }
  }
  return true;
}

// x = K^-1 rhs with the factors of factor_block (rhs is overwritten).
void apply_block(const LyapunovSolver::BlockLu& f, double* rhs, double* x) {
  const int m = f.m;
  const auto& K = f.lu;
  // The row interchanges first (the multipliers are stored in the final row order), then the
  // unit lower and the upper triangular solves.
  for (int col = 0; col < m; ++col)
    if (f.perm[col] != col) std::swap(rhs[col], rhs[f.perm[col]]);
  for (int col = 0; col < m; ++col)
    for (int r = col + 1; r < m; ++r) rhs[r] -= K[r][col] * rhs[col];
  for (int r = m - 1; r >= 0; --r) {
    double v = rhs[r];
    for (int k = r + 1; k < m; ++k) v -= K[r][k] * x[k];
    x[r] = v / K[r][r];
  }
}

}  // namespace

bool LyapunovSolver::factor(const Eigen::MatrixXd& K) {
  const int n = static_cast<int>(K.rows());
  if (!K.allFinite()) return false;
  T_ = K;
  U_.resize(n, n);
  std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
  int sdim = 0;
  int info = 0;
  const int lwork = std::max(1, 8 * n);
  if (lapack_work_.size() < lwork) lapack_work_.resize(lwork);
  dgees_("V", "N", nullptr, &n, T_.data(), &n, &sdim, wr.data(), wi.data(), U_.data(), &n,
         lapack_work_.data(), &lwork, nullptr, &info);
  block_lu_.clear();
  if (info != 0) return false;
  // Diagonal blocks of the real Schur form: 2 x 2 where a complex pair sits.
  block_start_.clear();
  for (int k = 0; k < n;) {
    block_start_.push_back(k);
    k += (k + 1 < n && T_(k + 1, k) != 0.0) ? 2 : 1;
  }
  block_start_.push_back(n);
  return true;
}

bool LyapunovSolver::solve(double shift, const Eigen::MatrixXd& C, Eigen::MatrixXd& E) {
  const auto n = T_.rows();
  // E = U X U' with (T + sI)' X + X (T + sI) = U' C U.
  work_.noalias() = U_.transpose() * C;
  rhs_.noalias() = work_ * U_;
  X_.resize(n, n);
  const double* T = T_.data();
  const auto ld = static_cast<int>(n);
  const std::size_t nb = block_start_.size() - 1;
  // Block (i, j) after all blocks above it in column j and left of it in row i:
  //   T_ii' X_ij + X_ij T_jj + 2 s X_ij = R_ij - sum_{k<i} T_ki' X_kj - sum_{k<j} X_ik T_kj.
  double local[4];
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const int r = block_start_[bi], p = block_start_[bi + 1] - r;
    for (std::size_t bj = 0; bj < nb; ++bj) {
      const int c = block_start_[bj], q = block_start_[bj + 1] - c;
      for (int b = 0; b < q; ++b)
        for (int a = 0; a < p; ++a) {
          double v = rhs_(r + a, c + b);
          const double* t_col = T + static_cast<std::ptrdiff_t>(ld) * (r + a);  // T(:, r+a)
          const double* x_col = X_.data() + static_cast<std::ptrdiff_t>(ld) * (c + b);
          for (int k = 0; k < r; ++k) v -= t_col[k] * x_col[k];
          const double* t_col2 = T + static_cast<std::ptrdiff_t>(ld) * (c + b);  // T(:, c+b)
          for (int k = 0; k < c; ++k) v -= X_(r + a, k) * t_col2[k];
          local[a + p * b] = v;
        }
      BlockLu f;
      if (!factor_block(T + r + static_cast<std::ptrdiff_t>(ld) * r, ld, p,
                        T + c + static_cast<std::ptrdiff_t>(ld) * c, ld, q, shift, f))
        return false;
      double xb[4];
      apply_block(f, local, xb);
      for (int b = 0; b < q; ++b)
        for (int a = 0; a < p; ++a) X_(r + a, c + b) = xb[a + p * b];
    }
  }
  work_.noalias() = U_ * X_;
  E.noalias() = work_ * U_.transpose();
  return E.allFinite();
}

bool LyapunovSolver::solve_symmetric(double shift, const Eigen::MatrixXd& C, Eigen::MatrixXd& E) {
  const auto n = T_.rows();
  // As solve() for symmetric C, where X and E are symmetric: only the upper triangle of the
  // transformed right-hand side is formed, only the blocks (i, j >= i) are solved (each mirrored
  // at once, so that every sum reads contiguous columns), and E is assembled from its upper
  // triangle.
  work_.noalias() = C.selfadjointView<Eigen::Upper>() * U_;
  rhs_.resize(n, n);
  rhs_.triangularView<Eigen::Upper>() = U_.transpose() * work_;
  X_.resize(n, n);
  // The block factors depend on the shift only; CVODE keeps its step (and so the shift) over
  // several Newton iterations, so they are kept for the last shift.
  const std::size_t nb = block_start_.size() - 1;
  if (!(cached_shift_ == shift) || block_lu_.empty()) {
    block_lu_.resize(nb * (nb + 1) / 2);
    const auto ld = static_cast<int>(n);
    for (std::size_t bi = 0; bi < nb; ++bi)
      for (std::size_t bj = bi; bj < nb; ++bj) {
        const int r = block_start_[bi], c = block_start_[bj];
        if (!factor_block(T_.data() + r + ld * r, ld, block_start_[bi + 1] - r,
                          T_.data() + c + ld * c, ld, block_start_[bj + 1] - c, shift,
                          block_lu_[pair_index(bi, bj)])) {
          block_lu_.clear();
          return false;
        }
      }
  }
  cached_shift_ = shift;
  solve_symmetric_blocks(0, nb);
  work_.noalias() = U_ * X_;
  E.resize(n, n);
  E.triangularView<Eigen::Upper>() = work_ * U_.transpose();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i) E(i, j) = E(j, i);
  return E.allFinite();
}

std::size_t LyapunovSolver::pair_index(std::size_t bi, std::size_t bj) const {
  const std::size_t nb = block_start_.size() - 1;
  return bi * (2 * nb - bi + 1) / 2 + (bj - bi);
}

// The diagonal blocks [b0, b1) of T as a smaller problem: T_11' X_11 + X_11 T_11 + 2s X_11 = R_11,
// R_11 holding the terms of the blocks before b0 already. Above kBlockedSize states it splits in
// two halves: X_11, then the Sylvester equation of X_12 with R_12 - X_11 T_12, then X_22 with
// R_22 - T_12' X_12 - X_12' T_12, which moves most of the work into matrix products (the
// recursive blocking of Jonsson and Kagstrom, ACM TOMS 28(4), 2002).
void LyapunovSolver::solve_symmetric_blocks(std::size_t b0, std::size_t b1) {
  const int r0 = block_start_[b0], r1 = block_start_[b1];
  if (r1 - r0 <= kBlockedSize) {
    symmetric_base(b0, b1);
    return;
  }
  const std::size_t m = split_block(b0, b1);
  const int rm = block_start_[m];
  const int n1 = rm - r0, n2 = r1 - rm;
  solve_symmetric_blocks(b0, m);
  rhs_.block(r0, rm, n1, n2).noalias() -= X_.block(r0, r0, n1, n1) * T_.block(r0, rm, n1, n2);
  solve_sylvester_blocks(b0, m, m, b1);
  sylvester_work_.noalias() = T_.block(r0, rm, n1, n2).transpose() * X_.block(r0, rm, n1, n2);
  rhs_.block(rm, rm, n2, n2).triangularView<Eigen::Upper>() -=
      sylvester_work_ + sylvester_work_.transpose();
  solve_symmetric_blocks(m, b1);
}

// T_II' Y + Y T_JJ + 2s Y = R_IJ for the blocks I = [i0, i1) before J = [j0, j1) (Y = X_IJ,
// mirrored into X_JI), R_IJ holding the terms of the blocks outside I and J already. The larger of
// I and J is split: the second half's right-hand side loses the first half's terms.
void LyapunovSolver::solve_sylvester_blocks(std::size_t i0, std::size_t i1, std::size_t j0,
                                            std::size_t j1) {
  const int ri0 = block_start_[i0], ri1 = block_start_[i1];
  const int cj0 = block_start_[j0], cj1 = block_start_[j1];
  const int ni = ri1 - ri0, nj = cj1 - cj0;
  if (ni <= kBlockedSize && nj <= kBlockedSize) {
    sylvester_base(i0, i1, j0, j1);
    return;
  }
  if (nj >= ni) {
    const std::size_t m = split_block(j0, j1);
    const int cm = block_start_[m];
    solve_sylvester_blocks(i0, i1, j0, m);
    rhs_.block(ri0, cm, ni, cj1 - cm).noalias() -=
        X_.block(ri0, cj0, ni, cm - cj0) * T_.block(cj0, cm, cm - cj0, cj1 - cm);
    solve_sylvester_blocks(i0, i1, m, j1);
  } else {
    const std::size_t m = split_block(i0, i1);
    const int rm = block_start_[m];
    solve_sylvester_blocks(i0, m, j0, j1);
    rhs_.block(rm, cj0, ri1 - rm, nj).noalias() -=
        T_.block(ri0, rm, rm - ri0, ri1 - rm).transpose() * X_.block(ri0, cj0, rm - ri0, nj);
    solve_sylvester_blocks(m, i1, j0, j1);
  }
}

// The block of [b0, b1) at which the states split most evenly (b0 < result < b1).
std::size_t LyapunovSolver::split_block(std::size_t b0, std::size_t b1) const {
  const int middle = (block_start_[b0] + block_start_[b1]) / 2;
  std::size_t m = b0 + 1;
  while (m + 1 < b1 && block_start_[m + 1] <= middle) ++m;
  return m;
}

// Block (bi, bj) of X (bi <= bj), mirrored into (bj, bi):
//   T_ii' X_ij + X_ij T_jj + 2 s X_ij = R_ij - sum_{k<i} T_ki' X_kj - sum_{k<j} X_ik T_kj,
// the first sum over the blocks from row_from, the second from col_from (the terms of the blocks
// before them are in R already).
void LyapunovSolver::solve_block(std::size_t bi, std::size_t bj, int row_from, int col_from) {
  const double* T = T_.data();
  double* Xd = X_.data();
  const auto ld = static_cast<std::ptrdiff_t>(T_.rows());
  const int r = block_start_[bi], p = block_start_[bi + 1] - r;
  const int c = block_start_[bj], q = block_start_[bj + 1] - c;
  double local[4], x[4];
  for (int b = 0; b < q; ++b)
    for (int a = 0; a < p; ++a) {
      const int i = r + a, j = c + b;
      // R_ij - sum T(k, i) X(k, j) - sum X(k, i) T(k, j)   (X symmetric: X(k, i) = X(i, k))
      double v = i <= j ? rhs_(i, j) : rhs_(j, i);
      const double* ti = T + ld * i;
      const double* xj = Xd + ld * j;
      double s0 = 0.0, s1 = 0.0;
      for (int k = row_from; k < r; ++k) s0 += ti[k] * xj[k];
      const double* xi = Xd + ld * i;
      const double* tj = T + ld * j;
      for (int k = col_from; k < c; ++k) s1 += xi[k] * tj[k];
      local[a + p * b] = v - s0 - s1;
    }
  apply_block(block_lu_[pair_index(bi, bj)], local, x);
  for (int b = 0; b < q; ++b)
    for (int a = 0; a < p; ++a) {
      X_(r + a, c + b) = x[a + p * b];
      X_(c + b, r + a) = x[a + p * b];
    }
}

// The blocks (i, j >= i) of [b0, b1) in order. For the whole matrix (b0 = 0) this is the
// unblocked Bartels-Stewart solve.
void LyapunovSolver::symmetric_base(std::size_t b0, std::size_t b1) {
  const int r0 = block_start_[b0];
  for (std::size_t bi = b0; bi < b1; ++bi)
    for (std::size_t bj = bi; bj < b1; ++bj) solve_block(bi, bj, r0, r0);
}

// The blocks I = [i0, i1) before J = [j0, j1), the sums within I and J.
void LyapunovSolver::sylvester_base(std::size_t i0, std::size_t i1, std::size_t j0,
                                    std::size_t j1) {
  for (std::size_t bi = i0; bi < i1; ++bi)
    for (std::size_t bj = j0; bj < j1; ++bj)
      solve_block(bi, bj, block_start_[i0], block_start_[j0]);
}

}  // namespace hale::iqc
