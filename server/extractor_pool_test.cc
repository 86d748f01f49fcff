#include "server/extractor_pool.h"

#include <gtest/gtest.h>

#include <mutex>
#include <thread>
#include <vector>

namespace bdx {
namespace {

using std::chrono::milliseconds;
using std::chrono::system_clock;

TEST(ExtractorPool, FullQueueIsRefusedAtOnceAndDeadlineEndsTheWait) {
  ExtractorPool pool(1, 1, FeatureOptions{});
  ExtractorPool::Lease held;
  ASSERT_EQ(pool.Take(system_clock::now() + milliseconds(100), {}, &held),
            ExtractorPool::Acquire::kOk);
  ASSERT_NE(held.get(), nullptr);

  // One waiter fits the queue and times out; a second concurrent one is refused.
  std::thread waiter([&] {
    ExtractorPool::Lease l;
    EXPECT_EQ(pool.Take(system_clock::now() + milliseconds(400), {}, &l),
              ExtractorPool::Acquire::kDeadline);
  });
  while (pool.waiting() == 0) std::this_thread::sleep_for(milliseconds(1));
  ExtractorPool::Lease refused;
  EXPECT_EQ(pool.Take(system_clock::now() + milliseconds(400), {}, &refused),
            ExtractorPool::Acquire::kQueueFull);
  waiter.join();
}

TEST(ExtractorPool, ReleasedExtractorGoesToTheWaiterAndCancelStopsWaiting) {
  ExtractorPool pool(1, 4, FeatureOptions{});
  auto held = std::make_unique<ExtractorPool::Lease>();
  ASSERT_EQ(pool.Take(system_clock::now() + milliseconds(100), {}, held.get()),
            ExtractorPool::Acquire::kOk);
  FeatureExtractor* first = held->get();
  std::thread waiter([&] {
    ExtractorPool::Lease l;
    EXPECT_EQ(pool.Take(system_clock::now() + std::chrono::seconds(30), {}, &l),
              ExtractorPool::Acquire::kOk);
    EXPECT_EQ(l.get(), first);  // the only extractor, handed over
  });
  while (pool.waiting() == 0) std::this_thread::sleep_for(milliseconds(1));
  held.reset();
  waiter.join();

  ExtractorPool::Lease again;
  ASSERT_EQ(pool.Take(system_clock::now() + milliseconds(100), {}, &again),
            ExtractorPool::Acquire::kOk);
  ExtractorPool::Lease cancelled;
  EXPECT_EQ(pool.Take(
                system_clock::now() + std::chrono::seconds(30), [] { return true; }, &cancelled),
            ExtractorPool::Acquire::kDeadline);
  pool.Shutdown();
  ExtractorPool::Lease after;
  EXPECT_EQ(pool.Take(system_clock::now() + milliseconds(100), {}, &after),
            ExtractorPool::Acquire::kShutdown);
}

TEST(ExtractorPool, WaitersAreServedInArrivalOrder) {
  ExtractorPool pool(1, 8, FeatureOptions{});
  auto held = std::make_unique<ExtractorPool::Lease>();
  ASSERT_EQ(pool.Take(system_clock::now() + milliseconds(100), {}, held.get()),
            ExtractorPool::Acquire::kOk);
  std::mutex order_mu;
  std::vector<int> order;
  std::vector<std::thread> waiters;
  for (int i = 0; i < 4; ++i) {
    waiters.emplace_back([&, i] {
      ExtractorPool::Lease l;
      ASSERT_EQ(pool.Take(system_clock::now() + std::chrono::seconds(30), {}, &l),
                ExtractorPool::Acquire::kOk);
      std::lock_guard<std::mutex> lock(order_mu);
      order.push_back(i);
    });
    // Let waiter i join the queue before waiter i + 1 arrives.
    while (pool.waiting() < i + 1) std::this_thread::sleep_for(milliseconds(1));
  }
  held.reset();
  for (std::thread& t : waiters) t.join();
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
}

}  // namespace
}  // namespace bdx
