// A fixed set of FeatureExtractors (one per worker; each owns its FFT plans and buffers, and
// is never used by two threads at once) with a bounded queue of requests waiting for one.
// The bound is the server's back-pressure: a full queue answers RESOURCE_EXHAUSTED at once
// instead of letting latency grow without limit.
#ifndef BEARINGDX_SERVER_EXTRACTOR_POOL_H_
#define BEARINGDX_SERVER_EXTRACTOR_POOL_H_

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "engine/dsp/features.h"

namespace bdx {

class ExtractorPool {
 public:
  enum class Acquire { kOk, kQueueFull, kDeadline, kShutdown };

  // Builds `workers` extractors now, one after another (FFT planning is not thread-safe).
  // At most `max_waiting` callers may wait for a free one.
  ExtractorPool(int workers, int max_waiting, const FeatureOptions& options);
  ~ExtractorPool();

  // Returns the extractor on destruction.
  class Lease {
   public:
    Lease() = default;
    Lease(Lease&& o) noexcept : pool_(o.pool_), index_(o.index_) { o.pool_ = nullptr; }
    Lease& operator=(Lease&& o) noexcept;
    ~Lease();
    FeatureExtractor* get() const;
    FeatureExtractor* operator->() const { return get(); }

   private:
    friend class ExtractorPool;
    Lease(ExtractorPool* pool, int index) : pool_(pool), index_(index) {}
    ExtractorPool* pool_ = nullptr;
    int index_ = -1;
  };

  // Takes a free extractor, waiting until `deadline` when none is free and fewer than
  // max_waiting callers wait already; waiting callers are served first come, first served.
  // `cancelled` (may be empty) is polled while waiting, so
  // a call the client or a server shutdown cancels stops waiting (kDeadline is returned).
  Acquire Take(std::chrono::system_clock::time_point deadline,
               const std::function<bool()>& cancelled, Lease* lease);

  // Wakes every waiter with kShutdown; later Take calls get kShutdown.
  void Shutdown();

  int workers() const { return static_cast<int>(extractors_.size()); }
  // Callers currently holding an extractor plus those waiting.
  int busy() const;
  int waiting() const;

 private:
  // A caller waiting for an extractor; Give hands one over by setting `index` (under mu_).
  struct Waiter {
    std::condition_variable cv;
    int index = -1;
  };

  void Give(int index);

  std::vector<std::unique_ptr<FeatureExtractor>> extractors_;
  const int max_waiting_;
  mutable std::mutex mu_;
  std::vector<int> free_;  // indices of free extractors (none while anyone waits)
  // The callers waiting for an extractor, oldest first: the pool serves in arrival order, and
  // a new caller never overtakes one that is already waiting.
  std::deque<Waiter*> queue_;
  bool shutdown_ = false;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_EXTRACTOR_POOL_H_
