// The compiled N_Vector kernels of iqc/fast_nvector.hpp against SUNDIALS' own serial operations
// (the N_V*_Serial functions of the installed library, called directly on plain N_VNew_Serial
// vectors), on seeded random data of lengths 1 to 1001 with magnitudes over six decades:
// - bit-identical: const, prod, div, scale, abs, inv, add const, compare, inv test, max norm, min,
//   and the linear sum where both products are exact (coefficients 0, +-1, powers of two), in
//   every special path of SUNDIALS' N_VLinearSum and in place;
// - within rounding, entry by entry: the linear sum with other coefficients, the fused linear
//   combination and scale-add-multi: for a = +-b SUNDIALS computes a (x +- y), and its fused
//   linear combination sums in another order. Both results lie within 2 u sum |c_k x_k| of the
//   exact value (u = 2^-53; checked against long double), so they differ by at most 4 u sum |c_k
//   x_k| (gamma_k for k terms);
// - sums (dot product, the weighted norms, l1 norm, the local squared sums, dot-prod-multi): the
//   kernels sum in four interleaved partial sums, SUNDIALS in one, so the last bits differ; both
//   are checked against a long double sum to the worst-case bound of recursive summation,
//   gamma_k sum |t_i| with k = n (SUNDIALS) or n/4 + 3 (four partial sums), and against each
//   other to the sum of the two. For n <= 3 the four-way sum is the sequential one: bit-identical.
// The header of fast_nvector.hpp says only the sums differ: MultiplyAddKernelsAreBitIdentical
// checks it for the multiply-adds, which holds since the project compiles with -ffp-contract=off.
#include "iqc/fast_nvector.hpp"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/random.hpp"
#include "tests/support/sundials_vectors.hpp"

namespace hale::iqc {
namespace {

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2.0;
const std::vector<sunindextype> kLengths = {1, 2, 3, 4, 5, 7, 8, 13, 196, 1001};

using testing::same_bits;
using testing::Vector;

double* data(const Vector& v) { return NV_DATA_S(v.get()); }

// Reference vectors (SUNDIALS' operations) and fast vectors (cloned from one prototype with the
// fast operations), filled with the same data.
class Pair {
 public:
  Pair(SUNContext ctx, sunindextype n, N_Vector fast_prototype)
      : n_(n), ref_(N_VNew_Serial(n, ctx)), fast_(N_VClone(fast_prototype)) {}
  void set(const std::vector<double>& values) {
    std::copy(values.begin(), values.end(), data(ref_));
    std::copy(values.begin(), values.end(), data(fast_));
  }
  N_Vector ref() const { return ref_.get(); }
  N_Vector fast() const { return fast_.get(); }
  // Entries that differ in any bit.
  [[nodiscard]] int mismatches() const {
    int m = 0;
    for (sunindextype i = 0; i < n_; ++i) m += same_bits(data(ref_)[i], data(fast_)[i]) ? 0 : 1;
    return m;
  }
  [[nodiscard]] double ref_at(sunindextype i) const { return data(ref_)[i]; }
  [[nodiscard]] double fast_at(sunindextype i) const { return data(fast_)[i]; }

 private:
  sunindextype n_;
  Vector ref_, fast_;
};

class FastNVector : public ::testing::Test {
 protected:
  testing::SundialsContext sundials;
  RandomEngine rng = make_engine(4242, 0, RandomStream::kSampling);

  Vector prototype(sunindextype n) {
    Vector p(N_VNew_Serial(n, sundials.ctx));
    use_fast_serial_ops(p.get());
    return p;
  }
  // Signed values with magnitudes from 1e-3 to 1e3.
  std::vector<double> random_values(sunindextype n) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (auto& x : v) x = standard_normal(rng) * std::pow(10.0, 6.0 * uniform01(rng) - 3.0);
    return v;
  }
};

TEST_F(FastNVector, InstallsItsOperationsAndClonesInheritThem) {
  const Vector p = prototype(5);
  const Vector clone(N_VClone(p.get()));
  const N_Vector_Ops ops = p->ops;
  // Every overridden operation is a new function, not SUNDIALS' own.
  EXPECT_NE(ops->nvlinearsum, &N_VLinearSum_Serial);
  EXPECT_NE(ops->nvconst, &N_VConst_Serial);
  EXPECT_NE(ops->nvprod, &N_VProd_Serial);
  EXPECT_NE(ops->nvdiv, &N_VDiv_Serial);
  EXPECT_NE(ops->nvscale, &N_VScale_Serial);
  EXPECT_NE(ops->nvabs, &N_VAbs_Serial);
  EXPECT_NE(ops->nvinv, &N_VInv_Serial);
  EXPECT_NE(ops->nvaddconst, &N_VAddConst_Serial);
  EXPECT_NE(ops->nvdotprod, &N_VDotProd_Serial);
  EXPECT_NE(ops->nvmaxnorm, &N_VMaxNorm_Serial);
  EXPECT_NE(ops->nvwrmsnorm, &N_VWrmsNorm_Serial);
  EXPECT_NE(ops->nvwrmsnormmask, &N_VWrmsNormMask_Serial);
  EXPECT_NE(ops->nvmin, &N_VMin_Serial);
  EXPECT_NE(ops->nvwl2norm, &N_VWL2Norm_Serial);
  EXPECT_NE(ops->nvl1norm, &N_VL1Norm_Serial);
  EXPECT_NE(ops->nvcompare, &N_VCompare_Serial);
  EXPECT_NE(ops->nvinvtest, &N_VInvTest_Serial);
  EXPECT_NE(ops->nvwsqrsumlocal, &N_VWSqrSumLocal_Serial);
  EXPECT_NE(ops->nvwsqrsummasklocal, &N_VWSqrSumMaskLocal_Serial);
  // The fused operations (off in a plain serial vector) are on.
  EXPECT_NE(ops->nvlinearcombination, nullptr);
  EXPECT_NE(ops->nvscaleaddmulti, nullptr);
  EXPECT_NE(ops->nvdotprodmulti, nullptr);
  EXPECT_EQ(clone->ops->nvlinearsum, ops->nvlinearsum);
  EXPECT_EQ(clone->ops->nvwrmsnorm, ops->nvwrmsnorm);
  EXPECT_EQ(clone->ops->nvlinearcombination, ops->nvlinearcombination);
  EXPECT_EQ(clone->ops->nvwsqrsumlocal, ops->nvwsqrsumlocal);
  // A plain vector keeps SUNDIALS' own operations.
  const Vector plain(N_VNew_Serial(5, sundials.ctx));
  EXPECT_EQ(plain->ops->nvlinearsum, &N_VLinearSum_Serial);
  EXPECT_EQ(plain->ops->nvlinearcombination, nullptr);
}

TEST_F(FastNVector, ElementwiseOperationsAreBitIdentical) {
  for (sunindextype n : kLengths) {
    const Vector proto = prototype(n);
    Pair x(sundials.ctx, n, proto.get()), y(sundials.ctx, n, proto.get()),
        z(sundials.ctx, n, proto.get());
    const auto xv = random_values(n), yv = random_values(n), zv = random_values(n);
    auto reset = [&] {
      x.set(xv);
      y.set(yv);
      z.set(zv);
    };
    // N_VLinearSum with exact products (so with or without FMA the same bits) in SUNDIALS' special
    // paths (sum, differences, a x - y, general) and in place.
    const double pairs[][2] = {{1.0, 1.0},  {1.0, -1.0}, {-1.0, 1.0},  {-1.0, 4.0},
                               {4.0, -1.0}, {0.0, 2.0},  {-1.0, -1.0}, {0.5, -8.0}};
    for (const auto& ab : pairs) {
      reset();
      N_VLinearSum_Serial(ab[0], x.ref(), ab[1], y.ref(), z.ref());
      N_VLinearSum(ab[0], x.fast(), ab[1], y.fast(), z.fast());
      EXPECT_EQ(z.mismatches(), 0) << "linear sum a=" << ab[0] << " b=" << ab[1] << " n=" << n;
      reset();  // y <- a x + y and x <- a x + b y
      N_VLinearSum_Serial(ab[0], x.ref(), ab[1], y.ref(), y.ref());
      N_VLinearSum(ab[0], x.fast(), ab[1], y.fast(), y.fast());
      EXPECT_EQ(y.mismatches(), 0) << "in place (z = y) a=" << ab[0] << " b=" << ab[1];
      reset();
      N_VLinearSum_Serial(ab[0], x.ref(), ab[1], y.ref(), x.ref());
      N_VLinearSum(ab[0], x.fast(), ab[1], y.fast(), x.fast());
      EXPECT_EQ(x.mismatches(), 0) << "in place (z = x) a=" << ab[0] << " b=" << ab[1];
    }
    reset();
    N_VConst_Serial(-3.25, z.ref());
    N_VConst(-3.25, z.fast());
    EXPECT_EQ(z.mismatches(), 0) << "const";
    N_VProd_Serial(x.ref(), y.ref(), z.ref());
    N_VProd(x.fast(), y.fast(), z.fast());
    EXPECT_EQ(z.mismatches(), 0) << "prod";
    N_VDiv_Serial(x.ref(), y.ref(), z.ref());
    N_VDiv(x.fast(), y.fast(), z.fast());
    EXPECT_EQ(z.mismatches(), 0) << "div";
    for (double c : {1.0, -1.0, 0.37, 0.0}) {
      N_VScale_Serial(c, x.ref(), z.ref());
      N_VScale(c, x.fast(), z.fast());
      EXPECT_EQ(z.mismatches(), 0) << "scale " << c;
      reset();
      N_VScale_Serial(c, x.ref(), x.ref());
      N_VScale(c, x.fast(), x.fast());
      EXPECT_EQ(x.mismatches(), 0) << "scale in place " << c;
      reset();
    }
    N_VAbs_Serial(x.ref(), z.ref());
    N_VAbs(x.fast(), z.fast());
    EXPECT_EQ(z.mismatches(), 0) << "abs";
    N_VInv_Serial(x.ref(), z.ref());
    N_VInv(x.fast(), z.fast());
    EXPECT_EQ(z.mismatches(), 0) << "inv";
    N_VAddConst_Serial(x.ref(), 0.125, z.ref());
    N_VAddConst(x.fast(), 0.125, z.fast());
    EXPECT_EQ(z.mismatches(), 0) << "add const";
    // Compare at a threshold that some entries equal exactly (|x| >= c is 1).
    std::vector<double> cv = xv;
    for (std::size_t i = 0; i < cv.size(); i += 3) cv[i] = i % 2 ? -0.5 : 0.5;
    x.set(cv);
    N_VCompare_Serial(0.5, x.ref(), z.ref());
    N_VCompare(0.5, x.fast(), z.fast());
    EXPECT_EQ(z.mismatches(), 0) << "compare";
    EXPECT_TRUE(same_bits(N_VMaxNorm_Serial(x.ref()), N_VMaxNorm(x.fast()))) << "max norm";
    EXPECT_TRUE(same_bits(N_VMin_Serial(x.ref()), N_VMin(x.fast()))) << "min";
    EXPECT_TRUE(same_bits(N_VMaxNorm_Serial(x.ref()), N_VMaxNormLocal(x.fast())))
        << "max norm local";
    EXPECT_TRUE(same_bits(N_VMin_Serial(x.ref()), N_VMinLocal(x.fast()))) << "min local";
    // Inverse test without and with zero entries: the flag and the entries written.
    for (bool zeros : {false, true}) {
      std::vector<double> iv = xv;
      if (zeros)
        for (std::size_t i = 0; i < iv.size(); i += 4) iv[i] = 0.0;
      x.set(iv);
      z.set(zv);
      const auto r = N_VInvTest_Serial(x.ref(), z.ref());
      const auto f = N_VInvTest(x.fast(), z.fast());
      EXPECT_EQ(r, f) << "inv test flag, zeros " << zeros;
      EXPECT_EQ(f, zeros ? SUNFALSE : SUNTRUE);
      EXPECT_EQ(z.mismatches(), 0) << "inv test entries, zeros " << zeros;
      z.set(zv);
      EXPECT_EQ(N_VInvTest_Serial(x.ref(), z.ref()), N_VInvTestLocal(x.fast(), z.fast()));
      EXPECT_EQ(z.mismatches(), 0) << "inv test local";
    }
  }
}

// Entry-wise comparison of a multiply-add result: both within 2 u m_i of the exact value
// (long double) and within 4 u m_i of each other, m_i = sum_k |c_k x_k,i|; `terms` multiply-adds
// per entry (gamma_terms instead of 2 u for longer combinations).
struct RoundingCheck {
  double worst = 0.0;  // |fast - ref| / (u m), over all entries checked
  long entries = 0, identical = 0;
  void check(const Pair& z, const std::vector<long double>& exact,
             const std::vector<double>& magnitude, int terms, const std::string& what) {
    const double k = std::max(2.0, static_cast<double>(terms));
    const double each = k * kUnitRoundoff / (1.0 - k * kUnitRoundoff);
    for (std::size_t i = 0; i < exact.size(); ++i) {
      const auto si = static_cast<sunindextype>(i);
      const double r = z.ref_at(si), f = z.fast_at(si), m = magnitude[i];
      const double e = static_cast<double>(exact[i]);
      EXPECT_LE(std::abs(r - e), each * m) << what << " SUNDIALS, entry " << i;
      EXPECT_LE(std::abs(f - e), each * m) << what << " fast, entry " << i;
      EXPECT_LE(std::abs(f - r), 2.0 * each * m) << what << ", entry " << i;
      if (m > 0.0) worst = std::max(worst, std::abs(f - r) / (kUnitRoundoff * m));
      ++entries;
      identical += same_bits(f, r) ? 1 : 0;
    }
  }
};

TEST_F(FastNVector, MultiplyAddKernelsAgreeWithinRounding) {
  RoundingCheck rc;
  for (sunindextype n : kLengths) {
    const Vector proto = prototype(n);
    const auto N = static_cast<std::size_t>(n);
    std::vector<Pair> X;
    for (int k = 0; k < 5; ++k) X.emplace_back(sundials.ctx, n, proto.get());
    Pair z(sundials.ctx, n, proto.get()), w(sundials.ctx, n, proto.get());
    std::vector<std::vector<double>> values;
    for (int k = 0; k < 5; ++k) values.push_back(random_values(n));
    const auto zv = random_values(n);
    auto reset = [&] {
      for (std::size_t k = 0; k < 5; ++k) X[k].set(values[k]);
      z.set(zv);
      w.set(zv);
    };
    // sum_k c_k X_k exactly, and sum_k |c_k X_k|.
    auto combination = [&](const std::vector<double>& c, int nvec, std::vector<long double>& exact,
                           std::vector<double>& magnitude) {
      exact.assign(N, 0.0L);
      magnitude.assign(N, 0.0);
      for (int k = 0; k < nvec; ++k)
        for (std::size_t i = 0; i < N; ++i) {
          const long double t = static_cast<long double>(c[static_cast<std::size_t>(k)]) *
                                values[static_cast<std::size_t>(k)][i];
          exact[i] += t;
          magnitude[i] += static_cast<double>(std::abs(t));
        }
    };
    std::vector<long double> exact;
    std::vector<double> magnitude;
    // N_VLinearSum with inexact products: SUNDIALS' general path, a x + y, a x - y, and a = +-b
    // (SUNDIALS: a (x +- y)); into z and in place.
    const double pairs[][2] = {{2.5, -0.75}, {1.0, 0.3},  {-0.3, 1.0}, {0.3, -1.0},
                               {0.7, 0.7},   {-2.5, 2.5}, {3.0, -3.0}};
    for (const auto& ab : pairs) {
      const std::vector<double> c = {ab[0], ab[1]};
      combination(c, 2, exact, magnitude);
      const std::string what =
          "linear sum a=" + std::to_string(ab[0]) + " b=" + std::to_string(ab[1]);
      for (int target = 0; target < 3; ++target) {  // z, y (= X_1), x (= X_0)
        reset();
        Pair& out = target == 0 ? z : X[static_cast<std::size_t>(target == 1 ? 1 : 0)];
        N_VLinearSum_Serial(ab[0], X[0].ref(), ab[1], X[1].ref(), out.ref());
        N_VLinearSum(ab[0], X[0].fast(), ab[1], X[1].fast(), out.fast());
        rc.check(out, exact, magnitude, 2, what + " target " + std::to_string(target));
      }
    }
    // Linear combination of 1 to 5 vectors into z, and in place into X_0 with c_0 = 1 and c_0 != 1
    // (the BDF corrector's forms).
    for (int nvec = 1; nvec <= 5; ++nvec)
      for (int form = 0; form < 3; ++form) {
        std::vector<double> c = {form == 1 ? 1.0 : 0.6, -1.3, 2.2, 0.45, -0.05};
        combination(c, nvec, exact, magnitude);
        reset();
        std::vector<N_Vector> r, f;
        for (const auto& p : X) {
          r.push_back(p.ref());
          f.push_back(p.fast());
        }
        const bool in_place = form > 0;
        ASSERT_EQ(N_VLinearCombination_Serial(nvec, c.data(), r.data(), in_place ? r[0] : z.ref()),
                  0);
        ASSERT_EQ(N_VLinearCombination(nvec, c.data(), f.data(), in_place ? f[0] : z.fast()), 0);
        rc.check(
            in_place ? X[0] : z, exact, magnitude, nvec,
            "linear combination nvec=" + std::to_string(nvec) + " form " + std::to_string(form));
        if (nvec == 1) {
          EXPECT_EQ((in_place ? X[0] : z).mismatches(), 0) << "one vector: a product, no sum";
        }
      }
    // Scale-add-multi Z_k = a_k x + Y_k (x = X_0, Y = X_1..X_3), into other vectors and in place.
    for (int nvec : {1, 3}) {
      std::vector<double> a = {0.3, -2.0, 1.1};
      for (bool in_place : {false, true}) {
        reset();
        std::vector<N_Vector> yr = {X[1].ref(), X[2].ref(), X[3].ref()},
                              yf = {X[1].fast(), X[2].fast(), X[3].fast()};
        std::vector<N_Vector> zr =
            in_place ? yr : std::vector<N_Vector>{z.ref(), w.ref(), X[4].ref()};
        std::vector<N_Vector> zf =
            in_place ? yf : std::vector<N_Vector>{z.fast(), w.fast(), X[4].fast()};
        ASSERT_EQ(N_VScaleAddMulti_Serial(nvec, a.data(), X[0].ref(), yr.data(), zr.data()), 0);
        ASSERT_EQ(N_VScaleAddMulti(nvec, a.data(), X[0].fast(), yf.data(), zf.data()), 0);
        Pair* outs[3] = {in_place ? &X[1] : &z, in_place ? &X[2] : &w, in_place ? &X[3] : &X[4]};
        for (int k = 0; k < nvec; ++k) {
          exact.assign(N, 0.0L);
          magnitude.assign(N, 0.0);
          for (std::size_t i = 0; i < N; ++i) {
            const long double t =
                static_cast<long double>(a[static_cast<std::size_t>(k)]) * values[0][i];
            exact[i] = t + values[static_cast<std::size_t>(k) + 1][i];
            magnitude[i] = static_cast<double>(std::abs(t)) +
                           std::abs(values[static_cast<std::size_t>(k) + 1][i]);
          }
          rc.check(*outs[k], exact, magnitude, 2,
                   "scale add multi nvec=" + std::to_string(nvec) + " in place " +
                       std::to_string(in_place));
        }
      }
    }
  }
  std::printf(
      "[ measured ] multiply-adds: %ld entries, %.1f %% bit-identical, worst |fast - SUNDIALS| "
      "%.2f u sum|c x|\n",
      rc.entries, 100.0 * static_cast<double>(rc.identical) / static_cast<double>(rc.entries),
      rc.worst);
}

// The claim of fast_nvector.hpp that only the sums differ from SUNDIALS, for a general linear sum
// (the path where SUNDIALS rounds both products) and scale-add-multi. It holds because the
// project compiles without contracted multiply-adds (-ffp-contract=off, CMakeLists.txt): GCC's
// default for C++ contracts a x + b y into one fused multiply-add in the x86-64-v3 build, which
// rounds once where SUNDIALS rounds twice, and this test failed then.
TEST_F(FastNVector, MultiplyAddKernelsAreBitIdentical) {
  const sunindextype n = 196;
  const Vector proto = prototype(n);
  Pair x(sundials.ctx, n, proto.get()), y(sundials.ctx, n, proto.get()),
      z(sundials.ctx, n, proto.get());
  x.set(random_values(n));
  y.set(random_values(n));
  N_VLinearSum_Serial(2.5, x.ref(), -0.75, y.ref(), z.ref());
  N_VLinearSum(2.5, x.fast(), -0.75, y.fast(), z.fast());
  EXPECT_EQ(z.mismatches(), 0) << "linear sum";
  double a[1] = {0.3};
  N_Vector yr[1] = {y.ref()}, zr[1] = {z.ref()}, yf[1] = {y.fast()}, zf[1] = {z.fast()};
  ASSERT_EQ(N_VScaleAddMulti_Serial(1, a, x.ref(), yr, zr), 0);
  ASSERT_EQ(N_VScaleAddMulti(1, a, x.fast(), yf, zf), 0);
  EXPECT_EQ(z.mismatches(), 0) << "scale add multi";
}

// Sum of terms t_i in long double (64-bit mantissa on x86-64; at n = 1001 its own error is far
// below the double bounds) and sum |t_i|.
struct ExactSum {
  long double value = 0.0L;
  double magnitude = 0.0;
};
template <class F>
ExactSum exact_sum(sunindextype n, F term) {
  ExactSum s;
  for (sunindextype i = 0; i < n; ++i) {
    const long double t = term(i);
    s.value += t;
    s.magnitude += static_cast<double>(std::abs(t));
  }
  return s;
}

double gamma(double k) { return k * kUnitRoundoff / (1.0 - k * kUnitRoundoff); }

TEST_F(FastNVector, SumsAgreeWithinTheRecursiveSummationBound) {
  double worst_fast = 0.0, worst_ref = 0.0;  // |error| / (u sum |t|)
  for (sunindextype n : kLengths) {
    const Vector proto = prototype(n);
    Pair x(sundials.ctx, n, proto.get()), w(sundials.ctx, n, proto.get()),
        id(sundials.ctx, n, proto.get());
    const auto xv = random_values(n), wv = random_values(n);
    std::vector<double> idv(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < idv.size(); ++i)
      idv[i] = (i % 3 == 0) ? 0.0 : (i % 3 == 1 ? 1.0 : -1.0);
    x.set(xv);
    w.set(wv);
    id.set(idv);
    const auto dn = static_cast<double>(n);
    const double k_ref = dn, k_fast = std::floor(dn / 4.0) + 3.0;
    const auto at = [](const std::vector<double>& v, sunindextype i) {
      return static_cast<long double>(v[static_cast<std::size_t>(i)]);
    };
    auto check = [&](const char* what, double ref, double fast, const ExactSum& exact,
                     double k_extra = 0.0) {
      // k_extra: the further roundings after the sum (division by n, square root: relative).
      const double e = static_cast<double>(exact.value);
      const double bound_ref = gamma(k_ref) * exact.magnitude + gamma(k_extra) * std::abs(e);
      const double bound_fast = gamma(k_fast) * exact.magnitude + gamma(k_extra) * std::abs(e);
      EXPECT_LE(std::abs(ref - e), bound_ref) << what << " SUNDIALS n=" << n;
      EXPECT_LE(std::abs(fast - e), bound_fast) << what << " fast n=" << n;
      EXPECT_LE(std::abs(fast - ref), bound_ref + bound_fast) << what << " n=" << n;
      if (n <= 3) {
        EXPECT_TRUE(same_bits(fast, ref)) << what << ": sequential for n <= 3, n=" << n;
      }
      if (exact.magnitude > 0.0) {
        worst_fast = std::max(worst_fast, std::abs(fast - e) / (kUnitRoundoff * exact.magnitude));
        worst_ref = std::max(worst_ref, std::abs(ref - e) / (kUnitRoundoff * exact.magnitude));
      }
    };
    const ExactSum dot = exact_sum(n, [&](sunindextype i) { return at(xv, i) * at(wv, i); });
    check("dot", N_VDotProd_Serial(x.ref(), w.ref()), N_VDotProd(x.fast(), w.fast()), dot);
    check("dot local", N_VDotProd_Serial(x.ref(), w.ref()), N_VDotProdLocal(x.fast(), w.fast()),
          dot);
    const ExactSum l1 = exact_sum(n, [&](sunindextype i) { return std::abs(at(xv, i)); });
    check("l1 norm", N_VL1Norm_Serial(x.ref()), N_VL1Norm(x.fast()), l1);
    check("l1 norm local", N_VL1Norm_Serial(x.ref()), N_VL1NormLocal(x.fast()), l1);
    const ExactSum sq =
        exact_sum(n, [&](sunindextype i) { return std::pow(at(xv, i) * at(wv, i), 2); });
    // The products (x w)^2 are rounded twice before the sum: two more relative roundings.
    check("wsqrsum local", N_VWSqrSumLocal_Serial(x.ref(), w.ref()),
          N_VWSqrSumLocal(x.fast(), w.fast()), sq, 2.0);
    ExactSum sq_norm = sq;
    sq_norm.value = std::sqrt(sq.value);
    sq_norm.magnitude = std::sqrt(sq.magnitude);
    // For a sum of non-negative terms the relative error halves under the square root; the bound
    // is taken on the squared sum and carried over: |sqrt(a) - sqrt(b)| <= |a - b| / (2 sqrt(b)).
    const double wl2_ref = N_VWL2Norm_Serial(x.ref(), w.ref()),
                 wl2_fast = N_VWL2Norm(x.fast(), w.fast());
    const double wl2_exact = static_cast<double>(sq_norm.value);
    EXPECT_LE(std::abs(wl2_fast - wl2_exact), (0.5 * gamma(k_fast + 2.0) + gamma(1.0)) * wl2_exact)
        << "wl2 n=" << n;
    EXPECT_LE(std::abs(wl2_ref - wl2_exact), (0.5 * gamma(k_ref + 2.0) + gamma(1.0)) * wl2_exact)
        << "wl2 n=" << n;
    if (n <= 3) {
      EXPECT_TRUE(same_bits(wl2_fast, wl2_ref));
    }
    const double rms_exact = static_cast<double>(std::sqrt(sq.value / static_cast<long double>(n)));
    const double rms_ref = N_VWrmsNorm_Serial(x.ref(), w.ref()),
                 rms_fast = N_VWrmsNorm(x.fast(), w.fast());
    EXPECT_LE(std::abs(rms_fast - rms_exact), (0.5 * gamma(k_fast + 3.0) + gamma(1.0)) * rms_exact)
        << "wrms n=" << n;
    EXPECT_LE(std::abs(rms_ref - rms_exact), (0.5 * gamma(k_ref + 3.0) + gamma(1.0)) * rms_exact)
        << "wrms n=" << n;
    if (n <= 3) {
      EXPECT_TRUE(same_bits(rms_fast, rms_ref));
    }
    // Masked: only entries with id > 0 count; the mean is still over all n entries.
    const ExactSum sqm = exact_sum(n, [&](sunindextype i) {
      return idv[static_cast<std::size_t>(i)] > 0.0 ? std::pow(at(xv, i) * at(wv, i), 2) : 0.0L;
    });
    check("wsqrsum mask local", N_VWSqrSumMaskLocal_Serial(x.ref(), w.ref(), id.ref()),
          N_VWSqrSumMaskLocal(x.fast(), w.fast(), id.fast()), sqm, 2.0);
    const double rmsm_exact =
        static_cast<double>(std::sqrt(sqm.value / static_cast<long double>(n)));
    const double rmsm_ref = N_VWrmsNormMask_Serial(x.ref(), w.ref(), id.ref());
    const double rmsm_fast = N_VWrmsNormMask(x.fast(), w.fast(), id.fast());
    EXPECT_LE(std::abs(rmsm_fast - rmsm_exact),
              (0.5 * gamma(k_fast + 3.0) + gamma(1.0)) * rmsm_exact)
        << "wrms mask n=" << n;
    EXPECT_LE(std::abs(rmsm_ref - rmsm_exact), (0.5 * gamma(k_ref + 3.0) + gamma(1.0)) * rmsm_exact)
        << "wrms mask n=" << n;
    if (n <= 3) {
      EXPECT_TRUE(same_bits(rmsm_fast, rmsm_ref));
    }
    // Dot-prod-multi of x with 1 and 3 vectors (SUNDIALS: N_VDotProd for one, its own loop for
    // more).
    for (int nvec : {1, 3}) {
      std::vector<N_Vector> yr = {w.ref(), x.ref(), id.ref()}, yf = {w.fast(), x.fast(), id.fast()};
      double dr[3], df[3];
      ASSERT_EQ(N_VDotProdMulti_Serial(nvec, x.ref(), yr.data(), dr), 0);
      ASSERT_EQ(N_VDotProdMulti(nvec, x.fast(), yf.data(), df), 0);
      const std::vector<double>* ys[] = {&wv, &xv, &idv};
      for (int k = 0; k < nvec; ++k) {
        const ExactSum e = exact_sum(n, [&](sunindextype i) { return at(xv, i) * at(*ys[k], i); });
        check("dot prod multi", dr[k], df[k], e);
      }
    }
  }
  std::printf("[ measured ] sums: worst error fast %.2f u sum|t|, SUNDIALS %.2f u sum|t|\n",
              worst_fast, worst_ref);
}

}  // namespace
}  // namespace hale::iqc
