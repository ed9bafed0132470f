// Ctrl-C handling (common/interrupt.hpp): a signal under a guard only raises the flag, and guards
// nest - each restores the handler it replaced, so a library call that installs its own guard
// inside a caller's (the campaign inside the study, the study inside Python) leaves the caller's
// handler in place.
#include "common/interrupt.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace hale {
namespace {

volatile std::sig_atomic_t g_outer_calls = 0;
extern "C" void outer_handler(int) { g_outer_calls = g_outer_calls + 1; }

struct ScopedHandler {
  struct sigaction previous {};
  ScopedHandler() {
    struct sigaction action {};
    action.sa_handler = outer_handler;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous);
  }
  ~ScopedHandler() { sigaction(SIGINT, &previous, nullptr); }
};

TEST(Interrupt, SignalUnderAGuardRaisesTheFlagOnly) {
  InterruptGuard::reset();
  const ScopedHandler outer;
  g_outer_calls = 0;
  {
    const InterruptGuard guard;
    EXPECT_FALSE(interrupt_requested());
    std::raise(SIGINT);
    EXPECT_TRUE(interrupt_requested());
    EXPECT_EQ(g_outer_calls, 0);
  }
  InterruptGuard::reset();
  EXPECT_FALSE(interrupt_requested());
  std::raise(SIGINT);  // the guard is gone: the handler before it runs again
  EXPECT_EQ(g_outer_calls, 1);
  EXPECT_FALSE(interrupt_requested());
}

TEST(Interrupt, NestedGuardsRestoreTheHandlerEachReplaced) {
  InterruptGuard::reset();
  const ScopedHandler outer;
  g_outer_calls = 0;
  {
    const InterruptGuard first;
    { const InterruptGuard second; }
    // The inner guard restored the outer guard's handler, not the one before both.
    std::raise(SIGINT);
    EXPECT_TRUE(interrupt_requested());
    EXPECT_EQ(g_outer_calls, 0);
    InterruptGuard::reset();
  }
  std::raise(SIGINT);
  EXPECT_EQ(g_outer_calls, 1) << "the outermost guard did not restore the caller's handler";
  EXPECT_FALSE(interrupt_requested());
}

}  // namespace
}  // namespace hale
