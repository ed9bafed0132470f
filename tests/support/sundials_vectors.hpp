#pragma once
// What the N_Vector kernel tests share: a SUNDIALS context for a test's lifetime, serial vectors
// owned by a unique_ptr, and a bitwise comparison of doubles.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <bit>
#include <cstdint>
#include <memory>

namespace hale::testing {

struct SundialsContext {
  SUNContext ctx = nullptr;
  SundialsContext() { SUNContext_Create(nullptr, &ctx); }
  ~SundialsContext() { SUNContext_Free(&ctx); }
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
};

struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
using Vector = std::unique_ptr<_generic_N_Vector, VectorFree>;

inline bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

}  // namespace hale::testing
