#pragma once
// Wall-clock durations for progress lines and timing reports.
#include <chrono>

namespace hale {

// Seconds elapsed on the steady clock since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace hale
