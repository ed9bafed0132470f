// The thread-count rule of every parallel section (common/threads.hpp): a request is kept when it
// is sane, and bounded by the work items and by kMaxThreadsPerProcessor per processor otherwise.
#include "common/threads.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace hale {
namespace {

TEST(Threads, RequestsAreBoundedByItemsAndProcessors) {
  const int processors = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int cap = kMaxThreadsPerProcessor * processors;
  EXPECT_EQ(bounded_threads(1, 8, 100), 1);
  EXPECT_EQ(bounded_threads(2, 8, 100), std::min(2, cap));
  EXPECT_EQ(bounded_threads(100000, 8, 54), std::min(54, cap));
  EXPECT_EQ(bounded_threads(100000, 8, 1000000), cap);
  EXPECT_EQ(bounded_threads(0, 3, 100), std::min(3, cap));  // 0: the default
  EXPECT_EQ(bounded_threads(0, 0, 100), 1);
  EXPECT_EQ(bounded_threads(7, 8, 0), 1);  // no work: one thread
  EXPECT_EQ(bounded_threads(7, 8, 3), 3);
}

}  // namespace
}  // namespace hale
