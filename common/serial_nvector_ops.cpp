#include "common/serial_nvector_ops.hpp"

#include <cmath>

namespace hale {
namespace {

using Index = sunindextype;

double* data(N_Vector v) { return NV_DATA_S(v); }
Index length(N_Vector v) { return NV_LENGTH_S(v); }

// z = a x + b y with SUNDIALS' special cases (N_VLinearSum_Serial): a few of them round
// differently from a x + b y (c (x + y) when a == b), so all are kept.
void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const Index n = length(x);
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  if ((b == 1.0 && z == y) || (a == 1.0 && z == x)) {  // y += a x, or x += b y
    const double c = z == y && b == 1.0 ? a : b;
    const double* v = z == y && b == 1.0 ? xd : yd;
    if (c == 1.0) {
      for (Index i = 0; i < n; ++i) zd[i] += v[i];
    } else if (c == -1.0) {
      for (Index i = 0; i < n; ++i) zd[i] -= v[i];
    } else {
      for (Index i = 0; i < n; ++i) zd[i] += c * v[i];
    }
    return;
  }
  if (a == 1.0 && b == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  if (a == 1.0 && b == -1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i] - yd[i];
    return;
  }
  if (a == -1.0 && b == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = yd[i] - xd[i];
    return;
  }
  if (a == 1.0 || b == 1.0) {  // z = c v1 + v2
    const bool unit_a = a == 1.0;
    const double c = unit_a ? b : a;
    const double* v1 = unit_a ? yd : xd;
    const double* v2 = unit_a ? xd : yd;
    for (Index i = 0; i < n; ++i) zd[i] = (c * v1[i]) + v2[i];
    return;
  }
  if (a == -1.0 || b == -1.0) {  // z = c v1 - v2
    const bool minus_a = a == -1.0;
    const double c = minus_a ? b : a;
    const double* v1 = minus_a ? yd : xd;
    const double* v2 = minus_a ? xd : yd;
    for (Index i = 0; i < n; ++i) zd[i] = (c * v1[i]) - v2[i];
    return;
  }
  if (a == b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (Index i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

// z = c x; SUNDIALS' copy and negation for c = 1 and -1 give the same bits as the product.
void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = c * xd[i];
}

// Sum of (x_i w_i)^2 in index order, as SUNDIALS' loop.
sunrealtype wsqrsum(N_Vector x, N_Vector w) {
  const double* xd = data(x);
  const double* wd = data(w);
  double sum = 0.0;
  for (Index i = 0, n = length(x); i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

sunrealtype wrms_norm(N_Vector x, N_Vector w) {
  const double mean = wsqrsum(x, w) / static_cast<double>(length(x));
  return mean <= 0.0 ? 0.0 : std::sqrt(mean);  // SUNRsqrt
}

void abs_value(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}

// z = 1 / x entry by entry (the error weights from the tolerances at every step).
void inverse(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

// Smallest entry, scanned from the first as SUNDIALS' loop (the check of the error weights).
sunrealtype minimum(N_Vector x) {
  const double* xd = data(x);
  double lowest = xd[0];
  for (Index i = 1, n = length(x); i < n; ++i)
    if (xd[i] < lowest) lowest = xd[i];
  return lowest;
}

// z = sum_k c_k X_k as SUNDIALS' fallback for a vector without the fused operation computes it:
// z = c_0 X_0, then z += c_k X_k for k = 1, 2, ..., a pass over the entries per term (so that
// the loops vectorise; each entry sees the same operations in the same order, also when z is one
// of the X_k).
int linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  double* zd = data(z);
  const Index n = length(z);
  scale(c[0], X[0], z);
  for (int k = 1; k < nvec; ++k) {
    const double ck = c[k];
    const double* xk = data(X[k]);
    for (Index i = 0; i < n; ++i) zd[i] += ck * xk[i];
  }
  return 0;
}

}  // namespace

void use_compiled_serial_ops(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvscale = scale;
  ops->nvabs = abs_value;
  ops->nvinv = inverse;
  ops->nvmin = minimum;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvwsqrsumlocal = wsqrsum;
  ops->nvlinearcombination = linear_combination;
}

}  // namespace hale
