#pragma once
// Ctrl-C for long jobs: while an InterruptGuard lives, the first SIGINT (or SIGTERM) only raises
// a process-wide flag, which the long loops poll - the campaign engine between runs, the IQC
// search between generations and polish iterations, the study between steps - so that finished
// work stays on disk and a resume continues it; a second one gets the default action and ends
// the process at once. Guards nest: each restores the handlers it replaced.
#include <atomic>
#include <csignal>

namespace hale {

class InterruptGuard {
 public:
  InterruptGuard();  // installs the handlers; leaves the flag as it is
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // Raised by the signal handler; lock-free, so setting it is async-signal-safe.
  static const std::atomic<bool>& flag();
  static void reset();

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// The flag, for loops that stop early when it is raised.
[[nodiscard]] inline bool interrupt_requested() noexcept {
  return InterruptGuard::flag().load(std::memory_order_relaxed);
}

// Exit status of a process stopped by SIGINT, by shell convention (128 + 2).
constexpr int kExitInterrupted = 130;

}  // namespace hale
