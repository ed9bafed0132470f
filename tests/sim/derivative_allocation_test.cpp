// sim::Dynamics::derivative claims to allocate nothing (sim/dynamics.hpp). Checked as the FCS step
// is (tests/fcs/modes_test.cpp): every allocation of this test program is counted, by a
// replacement of operator new and, outside the sanitizer builds (whose runtimes own the C
// allocator), by interposing malloc, calloc, realloc and the aligned allocators over glibc's
// (__libc_malloc, ...): Eigen's dynamic matrices come from malloc, not from operator new. On the
// shipped aircraft (data/hale/aircraft.yaml), trimmed, the right-hand side is evaluated over many
// states: free flight through a 1-cos gust and a wind time series, and on the launch trailer, from
// the first call on; and the same with the unsteady aerodynamics. The same state evaluated again
// must give the same bits (no scratch value of one call leaks into the next).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "sim/dynamics.hpp"
#include "sim/trim.hpp"
#include "test_aircraft.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// As in tests/fcs/modes_test.cpp: GCC 12 inlines these into gtest's `new TestClass` and, not
// seeing the replacement operator new above, warns of a malloc/delete mismatch; matched here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define HALE_TEST_COUNTS_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* malloc(std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
// Aligned allocations (C++17 aligned operator new comes here, through aligned_alloc).
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif

namespace hale::sim {
namespace {

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a(i)) != std::bit_cast<std::uint64_t>(b(i))) return false;
  return true;
}

// The counter sees allocations made through it (guards against a counter that never counts).
TEST(DerivativeAllocation, CounterSeesOperatorNewAndEigen) {
  const long before = g_allocations.load();
  auto* p = new int(3);
  delete p;
  EXPECT_GT(g_allocations.load(), before);
#ifdef HALE_TEST_COUNTS_MALLOC
  const long before_eigen = g_allocations.load();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(40);  // heap storage from Eigen's aligned malloc
  EXPECT_GT(g_allocations.load(), before_eigen);
  EXPECT_EQ(v.sum(), 0.0);
  const long before_aligned = g_allocations.load();
  void* p_aligned = std::aligned_alloc(64, 128);
  EXPECT_GT(g_allocations.load(), before_aligned);
  std::free(p_aligned);
#endif
}

void expect_no_allocation(const std::shared_ptr<const models::Aircraft>& aircraft) {
  const Dynamics d(aircraft);
  const TrimResult t = trim(d, {10.0, 50.0, 0.0});
  ASSERT_TRUE(t.converged) << t.reason;
  const StateLayout& layout = d.layout();
  const Eigen::Index n = layout.size();
  // Everything the loop needs, made before counting.
  DynamicsContext ctx = d.make_context();
  models::GustParams g;
  g.gradient_m = 12.0;
  g.amplitude_mps = 1.5;
  g.direction_e = -Eigen::Vector3d::UnitZ();
  ctx.wind.gust = g;
  ctx.wind.series.emplace_back(
      std::vector<double>{0.0, 0.5, 1.0, 4.0},
      std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, -0.2, 0.4),
                                   Eigen::Vector3d(-0.5, 0.1, -0.2), Eigen::Vector3d::Zero()},
      "test series");
  start_gust(d, t.state, ctx);
  Eigen::VectorXd x = t.state, xdot(n), first(n), again(n);
  const Eigen::Vector3d v_e =
      Dynamics::body_to_earth(t.state) * t.state.segment<3>(StateLayout::kVelocity);
  ControlInputs u = t.inputs;
  double sink = 0.0;

  long before = g_allocations.load();
  d.derivative(0.0, t.state, u, ctx, first);  // the very first call of a fresh context
  EXPECT_EQ(g_allocations.load(), before) << "first call";

  before = g_allocations.load();
  for (int k = 0; k < 400; ++k) {
    const double time = 0.01 * k;
    x = t.state;
    x.segment<3>(StateLayout::kPosition) += v_e * time;  // through the gust
    x(StateLayout::kVelocity) += 0.3 * std::sin(0.1 * k);
    x(StateLayout::kVelocity + 2) += 0.2 * std::cos(0.07 * k);
    x(StateLayout::kRate + 1) += 0.05 * std::sin(0.13 * k);
    x(StateLayout::kEuler) += 0.05 * std::sin(0.05 * k);  // some bank: lateral paths too
    if (layout.n_modes() > 0) {
      x.segment(layout.eta(), layout.n_modes()).array() += 0.01 * std::sin(0.2 * k);
      x.segment(layout.eta_dot(), layout.n_modes()).array() += 0.02 * std::cos(0.3 * k);
    }
    u.surface_commands_rad[0] = t.inputs.surface_commands_rad[0] + 0.02 * std::sin(0.11 * k);
    u.throttle = std::clamp(t.inputs.throttle + 0.1 * std::sin(0.09 * k), 0.0, 1.0);
    ctx.on_trailer = (k % 50) < 10;  // some evaluations held by the trailer
    d.derivative(time, x, u, ctx, xdot);
    sink += xdot.sum();
  }
  EXPECT_EQ(g_allocations.load(), before) << "400 evaluations";
  EXPECT_TRUE(std::isfinite(sink));

  // The first state again, with the context as it was then.
  ctx.on_trailer = false;
  d.derivative(0.0, t.state, t.inputs, ctx, again);
  EXPECT_TRUE(same_bits(first, again)) << "the same state gives the same derivative";
}

TEST(DerivativeAllocation, DerivativeAllocatesNothingOnTheShippedAircraft) {
  expect_no_allocation(testing::shipped_aircraft());
}

TEST(DerivativeAllocation, DerivativeAllocatesNothingWithTheUnsteadyAerodynamics) {
  expect_no_allocation(testing::shipped_unsteady_aircraft());
}

}  // namespace
}  // namespace hale::sim
