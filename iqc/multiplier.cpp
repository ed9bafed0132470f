#include "iqc/multiplier.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace hale::iqc {
namespace {

Eigen::MatrixXd kron_identity(const Eigen::MatrixXd& a, int n) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(a.rows() * n, a.cols() * n);
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      out.block(i * n, j * n, n, n).diagonal().setConstant(a(i, j));
  return out;
}

StateSpaceSample kron_identity(const StateSpaceSample& s, int n) {
  return {kron_identity(s.A, n), kron_identity(s.B, n), kron_identity(s.C, n),
          kron_identity(s.D, n)};
}

Eigen::MatrixXd block_diagonal(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(x.rows() + y.rows(), x.cols() + y.cols());
  out.topLeftCorner(x.rows(), x.cols()) = x;
  out.bottomRightCorner(y.rows(), y.cols()) = y;
  return out;
}

// Block-diagonal combination of two filters with inputs and outputs stacked.
StateSpaceSample block_diagonal(const StateSpaceSample& a, const StateSpaceSample& b) {
  return {block_diagonal(a.A, b.A), block_diagonal(a.B, b.B), block_diagonal(a.C, b.C),
          block_diagonal(a.D, b.D)};
}

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

std::vector<ParameterSpec> pd_parameters(int dim, const PdParameterisation& pd,
                                         const std::string& prefix) {
  std::vector<ParameterSpec> out;
  for (int i = 0; i < dim; ++i)
    out.push_back({prefix + "_scale_" + std::to_string(i), ParameterScale::kLog10, pd.log10_lower,
                   pd.log10_upper});
  for (int i = 1; i < dim; ++i)
    for (int j = 0; j < i; ++j)
      out.push_back({prefix + "_corr_" + std::to_string(i) + std::to_string(j),
                     ParameterScale::kLinear, -pd.max_correlation, pd.max_correlation});
  return out;
}

// X = diag(s) C diag(s) from dim log-scales and dim(dim-1)/2 partial correlations (C-vine
// construction of a Cholesky factor with unit rows): positive definite for |corr| < 1.
Eigen::MatrixXd pd_matrix(const double* theta, int dim, const PdParameterisation& pd) {
  Eigen::VectorXd s(dim);
  for (int i = 0; i < dim; ++i) s(i) = pd.reference * std::pow(10.0, theta[i]);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(dim, dim);
  L(0, 0) = 1.0;
  int k = dim;
  for (int i = 1; i < dim; ++i) {
    double remaining = 1.0;
    for (int j = 0; j < i; ++j) {
      const double z = theta[k++];
      L(i, j) = z * std::sqrt(remaining);
      remaining -= L(i, j) * L(i, j);
    }
    L(i, i) = std::sqrt(std::max(remaining, 0.0));
  }
  const Eigen::MatrixXd C = L * L.transpose();
  return s.asDiagonal() * C * s.asDiagonal();
}

// Coordinates in which X is linear: its upper triangle (row by row), each with the step scale
// max_k X_kk (steps relative to the size of X, so that a small diagonal entry can grow as fast as
// a large one).
void pd_linear(const double* theta, int dim, const PdParameterisation& pd, std::vector<double>& y,
               std::vector<double>& scale) {
  const Eigen::MatrixXd X = pd_matrix(theta, dim, pd);
  const double size = X.diagonal().maxCoeff();
  for (int i = 0; i < dim; ++i)
    for (int j = i; j < dim; ++j) {
      y.push_back(X(i, j));
      scale.push_back(size);
    }
}

// The inverse of pd_linear, clamped to the box (a correlation matrix that is not positive
// definite is first projected onto the positive definite ones); false if a diagonal entry of X is
// not positive.
bool pd_theta_from_linear(const double* y, int dim, const PdParameterisation& pd, double* theta) {
  Eigen::MatrixXd X(dim, dim);
  int k = 0;
  for (int i = 0; i < dim; ++i)
    for (int j = i; j < dim; ++j) X(i, j) = X(j, i) = y[k++];
  Eigen::VectorXd s(dim);
  for (int i = 0; i < dim; ++i) {
    if (!(X(i, i) > 0.0)) return false;
    s(i) = std::sqrt(X(i, i));
  }
  Eigen::MatrixXd C = s.cwiseInverse().asDiagonal() * X * s.cwiseInverse().asDiagonal();
  Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
    const Eigen::VectorXd ev = eig.eigenvalues().cwiseMax(1e-6);
    C = eig.eigenvectors() * ev.asDiagonal() * eig.eigenvectors().transpose();
    const Eigen::VectorXd d = C.diagonal().cwiseSqrt().cwiseInverse();
    C = d.asDiagonal() * C * d.asDiagonal();
    llt.compute(C);
    if (llt.info() != Eigen::Success) return false;
  }
  const Eigen::MatrixXd L = llt.matrixL();
  for (int i = 0; i < dim; ++i)
    theta[i] = std::clamp(std::log10(s(i) / pd.reference), pd.log10_lower, pd.log10_upper);
  k = dim;
  for (int i = 1; i < dim; ++i) {
    double remaining = 1.0;
    for (int j = 0; j < i; ++j) {
      const double z = remaining > 0.0 ? L(i, j) / std::sqrt(remaining) : 0.0;
      theta[k++] = std::clamp(z, -pd.max_correlation, pd.max_correlation);
      remaining -= L(i, j) * L(i, j);
    }
  }
  return true;
}

std::string basis_name(BasisKind k) { return k == BasisKind::kAllPass ? "all_pass" : "low_pass"; }

// Psi = diag(b psi (x) I_nv, psi (x) I_nw) shared by the dynamic and static-real classes.
StateSpaceSample scaled_pair_filter(BasisKind basis, int nu, double rho, double b, int nv, int nw) {
  const StateSpaceSample psi = basis_filter(basis, nu, rho);
  StateSpaceSample pv = kron_identity(psi, nv);
  pv.C *= b;
  pv.D *= b;
  return block_diagonal(pv, kron_identity(psi, nw));
}

class DynamicLtiBlock final : public IqcBlock {
 public:
  DynamicLtiBlock(int nv, int nw, double b, BasisKind basis, int nu, double rho,
                  PdParameterisation pd)
      : nv_(nv), nw_(nw), b_(b), basis_(basis), nu_(nu), rho_(rho), pd_(pd) {}
  std::string class_name() const override { return "dynamic_lti"; }
  int nv() const override { return nv_; }
  int nw() const override { return nw_; }
  StateSpaceSample filter() const override {
    return scaled_pair_filter(basis_, nu_, rho_, b_, nv_, nw_);
  }
  std::vector<ParameterSpec> parameters() const override {
    return pd_parameters(nu_ + 1, pd_, "X");
  }
  Eigen::MatrixXd matrix(const double* theta) const override {
    const Eigen::MatrixXd X = pd_matrix(theta, nu_ + 1, pd_);
    return block_diagonal(kron_identity(X, nv_), kron_identity(Eigen::MatrixXd(-X), nw_));
  }
  void linear_coordinates(const double* theta, std::vector<double>& y,
                          std::vector<double>& scale) const override {
    pd_linear(theta, nu_ + 1, pd_, y, scale);
  }
  bool theta_from_linear(const double* y, double* theta) const override {
    return pd_theta_from_linear(y, nu_ + 1, pd_, theta);
  }
  bool has_bound() const override { return true; }
  double bound() const override { return b_; }
  void set_bound(double b) override { b_ = b; }
  nlohmann::json describe(const double* theta) const override {
    return {{"class", class_name()},
            {"bound", b_},
            {"basis", basis_name(basis_)},
            {"nu", nu_},
            {"rho", rho_},
            {"nv", nv_},
            {"nw", nw_},
            {"X", to_json(pd_matrix(theta, nu_ + 1, pd_))}};
  }
  std::unique_ptr<IqcBlock> clone() const override {
    return std::make_unique<DynamicLtiBlock>(*this);
  }

 private:
  int nv_, nw_;
  double b_;
  BasisKind basis_;
  int nu_;
  double rho_;
  PdParameterisation pd_;
};

class StaticRealBlock final : public IqcBlock {
 public:
  StaticRealBlock(int n, double b, BasisKind basis, int nu, double rho, PdParameterisation pd,
                  double g_max)
      : n_(n), b_(b), basis_(basis), nu_(nu), rho_(rho), pd_(pd), g_max_(g_max) {}
  std::string class_name() const override { return "static_real"; }
  int nv() const override { return n_; }
  int nw() const override { return n_; }
  StateSpaceSample filter() const override {
    return scaled_pair_filter(basis_, nu_, rho_, b_, n_, n_);
  }
  std::vector<ParameterSpec> parameters() const override {
    auto p = pd_parameters(nu_ + 1, pd_, "X");
    for (int i = 1; i <= nu_; ++i)
      for (int j = 0; j < i; ++j)
        p.push_back({"G_" + std::to_string(i) + std::to_string(j), ParameterScale::kLinear, -g_max_,
                     g_max_});
    return p;
  }
  Eigen::MatrixXd skew(const double* theta, const Eigen::MatrixXd& X) const {
    const int dim = nu_ + 1;
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(dim, dim);
    int k = dim + dim * (dim - 1) / 2;
    for (int i = 1; i < dim; ++i)
      for (int j = 0; j < i; ++j) {
        G(i, j) = theta[k++] * std::sqrt(X(i, i) * X(j, j));
        G(j, i) = -G(i, j);
      }
    return G;
  }
  void linear_coordinates(const double* theta, std::vector<double>& y,
                          std::vector<double>& scale) const override {
    const int dim = nu_ + 1;
    pd_linear(theta, dim, pd_, y, scale);
    const Eigen::MatrixXd X = pd_matrix(theta, dim, pd_);
    const Eigen::MatrixXd G = skew(theta, X);
    for (int i = 1; i < dim; ++i)
      for (int j = 0; j < i; ++j) {
        y.push_back(G(i, j));
        scale.push_back(X.diagonal().maxCoeff());
      }
  }
  bool theta_from_linear(const double* y, double* theta) const override {
    const int dim = nu_ + 1;
    if (!pd_theta_from_linear(y, dim, pd_, theta)) return false;
    const Eigen::MatrixXd X = pd_matrix(theta, dim, pd_);
    int k = dim + dim * (dim - 1) / 2;
    int yk = dim * (dim + 1) / 2;
    for (int i = 1; i < dim; ++i)
      for (int j = 0; j < i; ++j)
        theta[k++] = std::clamp(y[yk++] / std::sqrt(X(i, i) * X(j, j)), -g_max_, g_max_);
    return true;
  }
  Eigen::MatrixXd matrix(const double* theta) const override {
    const Eigen::MatrixXd X = pd_matrix(theta, nu_ + 1, pd_);
    const Eigen::MatrixXd G = skew(theta, X);
    const Eigen::MatrixXd Xk = kron_identity(X, n_);
    const Eigen::MatrixXd Gk = kron_identity(G, n_);
    Eigen::MatrixXd M(2 * Xk.rows(), 2 * Xk.rows());
    M << Xk, Gk, Gk.transpose(), -Xk;
    return M;
  }
  bool has_bound() const override { return true; }
  double bound() const override { return b_; }
  void set_bound(double b) override { b_ = b; }
  nlohmann::json describe(const double* theta) const override {
    const Eigen::MatrixXd X = pd_matrix(theta, nu_ + 1, pd_);
    return {{"class", class_name()},
            {"bound", b_},
            {"basis", basis_name(basis_)},
            {"nu", nu_},
            {"rho", rho_},
            {"n", n_},
            {"X", to_json(X)},
            {"G", to_json(skew(theta, X))}};
  }
  std::unique_ptr<IqcBlock> clone() const override {
    return std::make_unique<StaticRealBlock>(*this);
  }

 private:
  int n_;
  double b_;
  BasisKind basis_;
  int nu_;
  double rho_;
  PdParameterisation pd_;
  double g_max_;
};

class SectorBlock final : public IqcBlock {
 public:
  SectorBlock(int n, double alpha, double beta, PdParameterisation pd)
      : n_(n), alpha_(alpha), beta_(beta), pd_(pd) {}
  std::string class_name() const override { return "sector"; }
  int nv() const override { return n_; }
  int nw() const override { return n_; }
  StateSpaceSample filter() const override {
    return {Eigen::MatrixXd::Zero(0, 0), Eigen::MatrixXd::Zero(0, 2 * n_),
            Eigen::MatrixXd::Zero(2 * n_, 0), Eigen::MatrixXd::Identity(2 * n_, 2 * n_)};
  }
  std::vector<ParameterSpec> parameters() const override {
    std::vector<ParameterSpec> p;
    for (int i = 0; i < n_; ++i)
      p.push_back({"lambda_" + std::to_string(i), ParameterScale::kLog10, pd_.log10_lower,
                   pd_.log10_upper});
    return p;
  }
  Eigen::VectorXd lambdas(const double* theta) const {
    Eigen::VectorXd l(n_);
    for (int i = 0; i < n_; ++i) l(i) = pd_.reference * std::pow(10.0, theta[i]);
    return l;
  }
  void linear_coordinates(const double* theta, std::vector<double>& y,
                          std::vector<double>& scale) const override {
    const Eigen::VectorXd l = lambdas(theta);
    for (int i = 0; i < n_; ++i) {
      y.push_back(l(i));
      scale.push_back(l.maxCoeff());
    }
  }
  bool theta_from_linear(const double* y, double* theta) const override {
    for (int i = 0; i < n_; ++i) {
      if (!(y[i] > 0.0)) return false;
      theta[i] = std::clamp(std::log10(y[i] / pd_.reference), pd_.log10_lower, pd_.log10_upper);
    }
    return true;
  }
  Eigen::MatrixXd matrix(const double* theta) const override {
    const Eigen::MatrixXd L = lambdas(theta).asDiagonal();
    Eigen::MatrixXd M(2 * n_, 2 * n_);
    M << -alpha_ * beta_ * L, 0.5 * (alpha_ + beta_) * L, 0.5 * (alpha_ + beta_) * L, -L;
    return M;
  }
  bool contains_zero() const override { return alpha_ <= 0.0 && beta_ >= 0.0; }
  std::pair<double, double> static_gains() const override { return {alpha_, beta_}; }
  nlohmann::json describe(const double* theta) const override {
    const Eigen::VectorXd l = lambdas(theta);
    return {{"class", class_name()},
            {"alpha", alpha_},
            {"beta", beta_},
            {"n", n_},
            {"lambda", std::vector<double>(l.data(), l.data() + l.size())}};
  }
  std::unique_ptr<IqcBlock> clone() const override { return std::make_unique<SectorBlock>(*this); }

 private:
  int n_;
  double alpha_, beta_;
  PdParameterisation pd_;
};

}  // namespace

StateSpaceSample basis_filter(BasisKind kind, int nu, double rho) {
  HALE_DEMAND(nu >= 0 && rho < 0.0, "basis_filter: nu >= 0 and rho < 0");
  StateSpaceSample s;
  s.A = Eigen::MatrixXd::Zero(nu, nu);
  s.B = Eigen::MatrixXd::Ones(nu, 1);
  s.C = Eigen::MatrixXd::Zero(nu + 1, nu);
  s.D = Eigen::MatrixXd::Zero(nu + 1, 1);
  s.D(0, 0) = 1.0;
  if (kind == BasisKind::kLowPass) {
    // Chain of lags: x_1' = rho x_1 + u, x_k' = rho x_k + x_{k-1}; output k is 1/(s-rho)^k u.
    s.B.setZero();
    if (nu > 0) s.B(0, 0) = 1.0;
    for (int k = 0; k < nu; ++k) {
      s.A(k, k) = rho;
      if (k > 0) s.A(k, k - 1) = 1.0;
      s.C(k + 1, k) = 1.0;
    }
  } else {
    // Cascade of all-pass sections (s+rho)/(s-rho) = 1 + 2 rho/(s-rho): section k has
    // x_k' = rho x_k + y_{k-1}, y_k = y_{k-1} + 2 rho x_k, with y_0 = u.
    for (int k = 0; k < nu; ++k) {
      s.A(k, k) = rho;
      for (int j = 0; j < k; ++j) s.A(k, j) = 2.0 * rho;
      for (int j = 0; j <= k; ++j) s.C(k + 1, j) = 2.0 * rho;
      s.D(k + 1, 0) = 1.0;
    }
  }
  return s;
}

std::unique_ptr<IqcBlock> make_dynamic_lti_block(int nv, int nw, double bound, BasisKind basis,
                                                 int nu, double rho, const PdParameterisation& pd) {
  return std::make_unique<DynamicLtiBlock>(nv, nw, bound, basis, nu, rho, pd);
}

std::unique_ptr<IqcBlock> make_static_real_block(int n, double bound, BasisKind basis, int nu,
                                                 double rho, const PdParameterisation& pd,
                                                 double g_max) {
  return std::make_unique<StaticRealBlock>(n, bound, basis, nu, rho, pd, g_max);
}

std::unique_ptr<IqcBlock> make_sector_block(int n, double alpha, double beta,
                                            const PdParameterisation& pd) {
  return std::make_unique<SectorBlock>(n, alpha, beta, pd);
}

IqcMultiplier::IqcMultiplier(const IqcMultiplier& other) {
  for (const auto& b : other.blocks_) blocks_.push_back(b->clone());
}

IqcMultiplier& IqcMultiplier::operator=(const IqcMultiplier& other) {
  if (this != &other) {
    blocks_.clear();
    for (const auto& b : other.blocks_) blocks_.push_back(b->clone());
  }
  return *this;
}

void IqcMultiplier::add(std::unique_ptr<IqcBlock> block) { blocks_.push_back(std::move(block)); }

int IqcMultiplier::nv() const {
  int n = 0;
  for (const auto& b : blocks_) n += b->nv();
  return n;
}

int IqcMultiplier::nw() const {
  int n = 0;
  for (const auto& b : blocks_) n += b->nw();
  return n;
}

int IqcMultiplier::nz() const {
  int n = 0;
  for (const auto& b : blocks_) n += static_cast<int>(b->filter().D.rows());
  return n;
}

int IqcMultiplier::num_parameters() const {
  int n = 0;
  for (const auto& b : blocks_) n += static_cast<int>(b->parameters().size());
  return n;
}

std::vector<ParameterSpec> IqcMultiplier::parameters() const {
  std::vector<ParameterSpec> all;
  for (std::size_t k = 0; k < blocks_.size(); ++k)
    for (auto p : blocks_[k]->parameters()) {
      p.name = "block" + std::to_string(k) + "." + p.name;
      all.push_back(p);
    }
  return all;
}

StateSpaceSample IqcMultiplier::filter() const {
  const int nv_all = nv();
  const int nw_all = nw();
  StateSpaceSample out;
  int ns = 0, nz_all = 0;
  std::vector<StateSpaceSample> f;
  for (const auto& b : blocks_) {
    f.push_back(b->filter());
    ns += static_cast<int>(f.back().A.rows());
    nz_all += static_cast<int>(f.back().D.rows());
  }
  out.A = Eigen::MatrixXd::Zero(ns, ns);
  out.B = Eigen::MatrixXd::Zero(ns, nv_all + nw_all);
  out.C = Eigen::MatrixXd::Zero(nz_all, ns);
  out.D = Eigen::MatrixXd::Zero(nz_all, nv_all + nw_all);
  int xo = 0, zo = 0, vo = 0, wo = 0;
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const auto& s = f[k];
    const int nx = static_cast<int>(s.A.rows());
    const int nzk = static_cast<int>(s.D.rows());
    const int nvk = blocks_[k]->nv();
    const int nwk = blocks_[k]->nw();
    out.A.block(xo, xo, nx, nx) = s.A;
    out.B.block(xo, vo, nx, nvk) = s.B.leftCols(nvk);
    out.B.block(xo, nv_all + wo, nx, nwk) = s.B.rightCols(nwk);
    out.C.block(zo, xo, nzk, nx) = s.C;
    out.D.block(zo, vo, nzk, nvk) = s.D.leftCols(nvk);
    out.D.block(zo, nv_all + wo, nzk, nwk) = s.D.rightCols(nwk);
    xo += nx;
    zo += nzk;
    vo += nvk;
    wo += nwk;
  }
  return out;
}

Eigen::MatrixXd IqcMultiplier::matrix(const std::vector<double>& theta) const {
  Eigen::MatrixXd M(0, 0);
  std::size_t offset = 0;
  for (const auto& b : blocks_) {
    M = block_diagonal(M, b->matrix(theta.data() + offset));
    offset += b->parameters().size();
  }
  return M;
}

void IqcMultiplier::linear_coordinates(const std::vector<double>& theta, std::vector<double>& y,
                                       std::vector<double>& scale) const {
  y.clear();
  scale.clear();
  std::size_t offset = 0;
  for (const auto& b : blocks_) {
    b->linear_coordinates(theta.data() + offset, y, scale);
    offset += b->parameters().size();
  }
}

bool IqcMultiplier::theta_from_linear(const std::vector<double>& y,
                                      std::vector<double>& theta) const {
  theta.assign(static_cast<std::size_t>(num_parameters()), 0.0);
  std::size_t offset = 0;
  for (const auto& b : blocks_) {
    if (!b->theta_from_linear(y.data() + offset, theta.data() + offset)) return false;
    offset += b->parameters().size();
  }
  return true;
}

nlohmann::json IqcMultiplier::describe(const std::vector<double>& theta) const {
  nlohmann::json out = nlohmann::json::array();
  std::size_t offset = 0;
  for (const auto& b : blocks_) {
    out.push_back(b->describe(theta.data() + offset));
    if (b->bound_is_fixed()) out.back()["fixed_bound"] = true;
    offset += b->parameters().size();
  }
  return out;
}

bool IqcMultiplier::contains_zero() const {
  for (const auto& b : blocks_)
    if (!b->contains_zero()) return false;
  return true;
}

bool IqcMultiplier::is_zero() const {
  if (blocks_.empty()) return false;
  for (const auto& b : blocks_)
    if (!b->has_bound() || b->bound() != 0.0) return false;
  return true;
}

int IqcMultiplier::set_bound(double b) {
  int changed = 0;
  for (auto& blk : blocks_)
    if (blk->has_bound() && !blk->bound_is_fixed()) {
      blk->set_bound(b);
      ++changed;
    }
  return changed;
}

bool IqcMultiplier::has_settable_bound() const {
  return std::any_of(blocks_.begin(), blocks_.end(),
                     [](const auto& blk) { return blk->has_bound() && !blk->bound_is_fixed(); });
}

LtvSystem extend_system(const LtvSystem& plant, int nw, int nv, const StateSpaceSample& psi) {
  const int ng = plant.nx();
  const int nd = plant.nu() - nw;
  const int ne = plant.ny() - nv;
  const int np = static_cast<int>(psi.A.rows());
  const int nz = static_cast<int>(psi.D.rows());
  const auto Bpv = psi.B.leftCols(nv);
  const auto Bpw = psi.B.rightCols(nw);
  const auto Dpv = psi.D.leftCols(nv);
  const auto Dpw = psi.D.rightCols(nw);
  std::vector<StateSpaceSample> out;
  for (const auto& s : plant.samples()) {
    const auto Cv = s.C.topRows(nv);
    const auto Dvw = s.D.topLeftCorner(nv, nw);
    const auto Dvd = s.D.topRightCorner(nv, nd);
    StateSpaceSample h;
    h.A = Eigen::MatrixXd::Zero(ng + np, ng + np);
    h.A.topLeftCorner(ng, ng) = s.A;
    h.A.bottomLeftCorner(np, ng) = Bpv * Cv;
    h.A.bottomRightCorner(np, np) = psi.A;
    h.B = Eigen::MatrixXd::Zero(ng + np, nw + nd);
    h.B.topRows(ng) = s.B;
    h.B.bottomLeftCorner(np, nw) = Bpv * Dvw + Bpw;
    h.B.bottomRightCorner(np, nd) = Bpv * Dvd;
    h.C = Eigen::MatrixXd::Zero(nz + ne, ng + np);
    h.C.topLeftCorner(nz, ng) = Dpv * Cv;
    h.C.topRightCorner(nz, np) = psi.C;
    h.C.bottomLeftCorner(ne, ng) = s.C.bottomRows(ne);
    h.D = Eigen::MatrixXd::Zero(nz + ne, nw + nd);
    h.D.topLeftCorner(nz, nw) = Dpv * Dvw + Dpw;
    h.D.topRightCorner(nz, nd) = Dpv * Dvd;
    h.D.bottomRows(ne) = s.D.bottomRows(ne);
    out.push_back(std::move(h));
  }
  LtvSystem H(plant.time_s(), std::move(out));
  return H;
}

}  // namespace hale::iqc
