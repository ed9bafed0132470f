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

// Solves A' X + X B + 2 s X = R for 1x1 or 2x2 blocks A (p x p) and B (q x q) through the
// Kronecker form (I_q (x) A' + B' (x) I_p + 2 s I) vec(X) = vec(R), at most 4 x 4, by Gaussian
// elimination with partial pivoting. Returns false if the block system is singular.
bool solve_block(const double* A, int lda, int p, const double* B, int ldb, int q, double shift,
                 const double* R, double* X, int ldx) {
  const int m = p * q;
  double K[4][4] = {};
  double rhs[4];
  // vec index of X(a, b) is a + p b.
  for (int b = 0; b < q; ++b)
    for (int a = 0; a < p; ++a) {
      const int row = a + p * b;
      rhs[row] = R[row];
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
    if (!(std::abs(K[piv][col]) > 0.0)) return false;
    if (piv != col) {
      for (int k = 0; k < m; ++k) std::swap(K[piv][k], K[col][k]);
      std::swap(rhs[piv], rhs[col]);
    }
    for (int r = col + 1; r < m; ++r) {
      const double f = K[r][col] / K[col][col];
      for (int k = col + 1; k < m; ++k) K[r][k] -= f * K[col][k];
      rhs[r] -= f * rhs[col];
    }
  }
  double sol[4];
  for (int r = m - 1; r >= 0; --r) {
    double v = rhs[r];
    for (int k = r + 1; k < m; ++k) v -= K[r][k] * sol[k];
    sol[r] = v / K[r][r];
  }
  for (int b = 0; b < q; ++b)
    for (int a = 0; a < p; ++a) X[a + ldx * b] = sol[a + p * b];
  return true;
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
      double* x = X_.data() + r + static_cast<std::ptrdiff_t>(ld) * c;
      if (!solve_block(T + r + static_cast<std::ptrdiff_t>(ld) * r, ld, p,
                       T + c + static_cast<std::ptrdiff_t>(ld) * c, ld, q, shift, local, x, ld))
        return false;
    }
  }
  work_.noalias() = U_ * X_;
  E.noalias() = work_ * U_.transpose();
  return E.allFinite();
}

}  // namespace hale::iqc
