#pragma once
// How many threads a parallel section uses: one rule for every OpenMP loop and thread pool of the
// project. Threads beyond the processors only oversubscribe, and far beyond them (tens of
// thousands) the OpenMP runtime fails to create them and crashes; so a request is bounded by the
// number of work items and by kMaxThreadsPerProcessor per processor. Results never depend on the
// thread count, so bounding it changes nothing but the time.
#include <algorithm>
#include <thread>

namespace hale {

inline constexpr int kMaxThreadsPerProcessor = 4;

// `requested` > 0: that many; 0: `default_threads` (the OpenMP default or the processors); at
// most one per work item and kMaxThreadsPerProcessor per processor, at least 1.
inline int bounded_threads(int requested, int default_threads, long items) {
  const long processors = std::max(1L, static_cast<long>(std::thread::hardware_concurrency()));
  const long wanted = requested > 0 ? requested : std::max(default_threads, 1);
  return static_cast<int>(
      std::max(1L, std::min({wanted, std::max(items, 1L), kMaxThreadsPerProcessor * processors})));
}

}  // namespace hale
