#include "iqc/fast_nvector.hpp"

#include <algorithm>
#include <cmath>

namespace hale::iqc {
namespace {

using Index = sunindextype;

double* data(N_Vector v) { return NV_DATA_S(v); }
Index length(N_Vector v) { return NV_LENGTH_S(v); }

// Sum of f(i) over i in [0, n) in four interleaved partial sums.
template <class F>
double sum4(Index n, F f) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  Index i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += f(i);
    s1 += f(i + 1);
    s2 += f(i + 2);
    s3 += f(i + 3);
  }
  for (; i < n; ++i) s0 += f(i);
  return (s0 + s1) + (s2 + s3);
}

void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const Index n = length(x);
  for (Index i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

void set_const(sunrealtype c, N_Vector z) { std::fill(data(z), data(z) + length(z), c); }

void prod(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void div(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = c * xd[i];
}

void abs_value(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inv(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_const(N_Vector x, sunrealtype b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] + b;
}

sunrealtype dot(N_Vector x, N_Vector y) {
  const double* xd = data(x);
  const double* yd = data(y);
  return sum4(length(x), [&](Index i) { return xd[i] * yd[i]; });
}

sunrealtype max_norm(N_Vector x) {
  const double* xd = data(x);
  double m = 0.0;
  for (Index i = 0, n = length(x); i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}

sunrealtype wsqrsum(N_Vector x, N_Vector w) {
  const double* xd = data(x);
  const double* wd = data(w);
  return sum4(length(x), [&](Index i) {
    const double p = xd[i] * wd[i];
    return p * p;
  });
}

sunrealtype wsqrsum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const double* xd = data(x);
  const double* wd = data(w);
  const double* idd = data(id);
  return sum4(length(x), [&](Index i) {
    const double p = xd[i] * wd[i];
    return idd[i] > 0.0 ? p * p : 0.0;
  });
}

sunrealtype wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(wsqrsum(x, w) / static_cast<double>(length(x)));
}

sunrealtype wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(wsqrsum_mask(x, w, id) / static_cast<double>(length(x)));
}

sunrealtype min_value(N_Vector x) {
  const double* xd = data(x);
  return *std::min_element(xd, xd + length(x));
}

sunrealtype wl2_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqrsum(x, w)); }

sunrealtype l1_norm(N_Vector x) {
  const double* xd = data(x);
  return sum4(length(x), [&](Index i) { return std::abs(xd[i]); });
}

void compare(sunrealtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = length(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

sunbooleantype inv_test(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  bool ok = true;
  for (Index i = 0, n = length(x); i < n; ++i) {
    if (xd[i] == 0.0) {
      ok = false;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  }
  return ok ? SUNTRUE : SUNFALSE;
}

// z = sum_k c_k X_k; z may be X_0 (each entry is read before it is written).
int linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  double* zd = data(z);
  const Index n = length(z);
  if (nvec == 1) {
    const double* x0 = data(X[0]);
    for (Index i = 0; i < n; ++i) zd[i] = c[0] * x0[i];
    return 0;
  }
  if (nvec == 2) {
    const double* x0 = data(X[0]);
    const double* x1 = data(X[1]);
    for (Index i = 0; i < n; ++i) zd[i] = c[0] * x0[i] + c[1] * x1[i];
    return 0;
  }
  for (Index i = 0; i < n; ++i) {
    double s = c[0] * data(X[0])[i];
    for (int k = 1; k < nvec; ++k) s += c[k] * data(X[k])[i];
    zd[i] = s;
  }
  return 0;
}

// Z_k = a_k x + Y_k (Z_k may be Y_k).
int scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const double* xd = data(x);
  const Index n = length(x);
  for (int k = 0; k < nvec; ++k) {
    const double* yd = data(Y[k]);
    double* zd = data(Z[k]);
    for (Index i = 0; i < n; ++i) zd[i] = a[k] * xd[i] + yd[i];
  }
  return 0;
}

int dot_prod_multi(int nvec, N_Vector x, N_Vector* Y, sunrealtype* d) {
  for (int k = 0; k < nvec; ++k) d[k] = dot(x, Y[k]);
  return 0;
}

}  // namespace

void use_fast_serial_ops(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = set_const;
  ops->nvprod = prod;
  ops->nvdiv = div;
  ops->nvscale = scale;
  ops->nvabs = abs_value;
  ops->nvinv = inv;
  ops->nvaddconst = add_const;
  ops->nvdotprod = dot;
  ops->nvmaxnorm = max_norm;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvwrmsnormmask = wrms_norm_mask;
  ops->nvmin = min_value;
  ops->nvwl2norm = wl2_norm;
  ops->nvl1norm = l1_norm;
  ops->nvcompare = compare;
  ops->nvinvtest = inv_test;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
  ops->nvdotprodmulti = dot_prod_multi;
  ops->nvdotprodlocal = dot;
  ops->nvmaxnormlocal = max_norm;
  ops->nvminlocal = min_value;
  ops->nvl1normlocal = l1_norm;
  ops->nvinvtestlocal = inv_test;
  ops->nvwsqrsumlocal = wsqrsum;
  ops->nvwsqrsummasklocal = wsqrsum_mask;
}

}  // namespace hale::iqc
