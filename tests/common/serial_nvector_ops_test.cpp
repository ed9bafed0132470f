// The simulator's compiled N_Vector kernels (common/serial_nvector_ops.hpp) against SUNDIALS' own
// serial operations, called on plain N_VNew_Serial vectors: the header claims the same bits, so
// every result is compared bit for bit, on seeded random data (lengths 1 to 1001, magnitudes over
// six decades), in every special path of SUNDIALS' N_VLinearSum (coefficients +-1, a = b, a = -b,
// general) and in place, for the inverse, the minimum, the weighted RMS norm and its local squared
// sum, and for the linear combination against SUNDIALS' fallback (a vector without the fused
// operation).
#include "common/serial_nvector_ops.hpp"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "common/random.hpp"
#include "tests/support/sundials_vectors.hpp"

namespace hale {
namespace {

using testing::same_bits;
using testing::Vector;

class SerialNVectorOps : public ::testing::Test {
 protected:
  testing::SundialsContext sundials;
  RandomEngine rng = make_engine(777, 0, RandomStream::kSampling);
  std::vector<Vector> keep;  // every vector made, destroyed with the test

  // A plain vector (SUNDIALS' operations) or one with the compiled operations, holding `values`.
  N_Vector vector(const std::vector<double>& values, bool compiled) {
    N_Vector v = N_VNew_Serial(static_cast<sunindextype>(values.size()), sundials.ctx);
    if (compiled) use_compiled_serial_ops(v);
    std::copy(values.begin(), values.end(), NV_DATA_S(v));
    keep.emplace_back(v);
    return v;
  }
  std::vector<double> random_values(std::size_t n) {
    std::vector<double> v(n);
    for (auto& x : v) x = standard_normal(rng) * std::pow(10.0, 6.0 * uniform01(rng) - 3.0);
    return v;
  }
  static int mismatches(N_Vector a, N_Vector b) {
    int m = 0;
    for (sunindextype i = 0; i < NV_LENGTH_S(a); ++i)
      m += same_bits(NV_DATA_S(a)[i], NV_DATA_S(b)[i]) ? 0 : 1;
    return m;
  }
};

const std::vector<std::size_t> kLengths = {1, 2, 3, 5, 8, 13, 300, 1001};

TEST_F(SerialNVectorOps, ClonesInheritTheOperations) {
  const N_Vector p = vector(random_values(4), true);
  const Vector clone(N_VClone(p));
  EXPECT_NE(p->ops->nvlinearsum, &N_VLinearSum_Serial);
  EXPECT_EQ(clone->ops->nvlinearsum, p->ops->nvlinearsum);
  EXPECT_EQ(clone->ops->nvwrmsnorm, p->ops->nvwrmsnorm);
  EXPECT_EQ(clone->ops->nvlinearcombination, p->ops->nvlinearcombination);
}

TEST_F(SerialNVectorOps, LinearSumIsBitIdenticalInEveryPathAndInPlace) {
  const std::vector<std::pair<double, double>> coefficients = {
      {1.0, 1.0},   {1.0, -1.0},  {-1.0, 1.0},   {1.0, 0.37},  {0.37, 1.0},     {-1.0, 0.37},
      {0.37, -1.0}, {0.37, 0.37}, {0.37, -0.37}, {2.5, -0.75}, {-1.3e-3, 7.1e2}};
  for (const std::size_t n : kLengths)
    for (const auto& [a, b] : coefficients) {
      const std::vector<double> xv = random_values(n), yv = random_values(n);
      // z separate, z = y and z = x.
      for (int target = 0; target < 3; ++target) {
        N_Vector xr = vector(xv, false), yr = vector(yv, false), zr = vector(xv, false);
        N_Vector xc = vector(xv, true), yc = vector(yv, true), zc = vector(xv, true);
        N_Vector out_r = target == 0 ? zr : target == 1 ? yr : xr;
        N_Vector out_c = target == 0 ? zc : target == 1 ? yc : xc;
        N_VLinearSum_Serial(a, xr, b, yr, out_r);
        N_VLinearSum(a, xc, b, yc, out_c);
        EXPECT_EQ(mismatches(out_r, out_c), 0)
            << "a = " << a << ", b = " << b << ", n = " << n << ", target " << target;
      }
    }
}

TEST_F(SerialNVectorOps, ScaleAbsInverseMinAndTheWeightedNormAreBitIdentical) {
  for (const std::size_t n : kLengths) {
    const std::vector<double> xv = random_values(n), wv = random_values(n);
    for (const double c : {1.0, -1.0, 0.0, 3.7e-2}) {
      N_Vector xr = vector(xv, false), zr = vector(xv, false);
      N_Vector xc = vector(xv, true), zc = vector(xv, true);
      N_VScale_Serial(c, xr, zr);
      N_VScale(c, xc, zc);
      EXPECT_EQ(mismatches(zr, zc), 0) << "scale " << c << ", n = " << n;
    }
    N_Vector xr = vector(xv, false), wr = vector(wv, false), zr = vector(xv, false);
    N_Vector xc = vector(xv, true), wc = vector(wv, true), zc = vector(xv, true);
    N_VAbs_Serial(xr, zr);
    N_VAbs(xc, zc);
    EXPECT_EQ(mismatches(zr, zc), 0) << "abs, n = " << n;
    N_Vector ir = vector(xv, false), ic = vector(xv, true);
    N_VInv_Serial(xr, ir);
    N_VInv(xc, ic);
    EXPECT_EQ(mismatches(ir, ic), 0) << "inverse, n = " << n;
    EXPECT_TRUE(same_bits(N_VMin_Serial(xr), N_VMin(xc))) << "min, n = " << n;
    EXPECT_TRUE(same_bits(N_VWrmsNorm_Serial(xr, wr), N_VWrmsNorm(xc, wc))) << "n = " << n;
    EXPECT_TRUE(same_bits(N_VWSqrSumLocal_Serial(xr, wr), N_VWSqrSumLocal(xc, wc))) << "n = " << n;
  }
}

// SUNDIALS' N_VLinearCombination without the fused operation (the serial vector's default) is
// a scale and a linear sum per further term; the compiled one must give those bits, also when
// z is one of the terms (as the integrators use it).
TEST_F(SerialNVectorOps, LinearCombinationIsBitIdenticalToSundialsFallback) {
  for (const std::size_t n : kLengths)
    for (const int terms : {1, 2, 3, 6}) {
      for (const bool z_is_first : {false, true}) {
        std::vector<std::vector<double>> values;
        std::vector<double> c;
        for (int k = 0; k < terms; ++k) {
          values.push_back(random_values(n));
          c.push_back(standard_normal(rng));
        }
        std::vector<N_Vector> xr, xc;
        for (const auto& v : values) {
          xr.push_back(vector(v, false));
          xc.push_back(vector(v, true));
        }
        N_Vector zr = z_is_first ? xr[0] : vector(values[0], false);
        N_Vector zc = z_is_first ? xc[0] : vector(values[0], true);
        ASSERT_EQ(xr[0]->ops->nvlinearcombination, nullptr) << "SUNDIALS' fused operation is on";
        ASSERT_EQ(N_VLinearCombination(terms, c.data(), xr.data(), zr), 0);
        ASSERT_EQ(N_VLinearCombination(terms, c.data(), xc.data(), zc), 0);
        EXPECT_EQ(mismatches(zr, zc), 0)
            << terms << " terms, n = " << n << (z_is_first ? ", z = X_0" : "");
      }
    }
}

}  // namespace
}  // namespace hale
