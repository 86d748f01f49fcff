#include "server/extractor_pool.h"

#include <algorithm>

namespace bdx {

ExtractorPool::ExtractorPool(int workers, int max_waiting, const FeatureOptions& options)
    : max_waiting_(max_waiting) {
  for (int i = 0; i < workers; ++i) {
    extractors_.push_back(std::make_unique<FeatureExtractor>(options));
    free_.push_back(i);
  }
}

ExtractorPool::~ExtractorPool() = default;

ExtractorPool::Lease& ExtractorPool::Lease::operator=(Lease&& o) noexcept {
  if (this != &o) {
    if (pool_) pool_->Give(index_);
    pool_ = o.pool_;
    index_ = o.index_;
    o.pool_ = nullptr;
  }
  return *this;
}

ExtractorPool::Lease::~Lease() {
  if (pool_) pool_->Give(index_);
}

FeatureExtractor* ExtractorPool::Lease::get() const {
  return pool_ ? pool_->extractors_[index_].get() : nullptr;
}

ExtractorPool::Acquire ExtractorPool::Take(std::chrono::system_clock::time_point deadline,
                                           const std::function<bool()>& cancelled, Lease* lease) {
  std::unique_lock<std::mutex> lock(mu_);
  if (shutdown_) return Acquire::kShutdown;
  if (!free_.empty() && queue_.empty()) {
    const int index = free_.back();
    free_.pop_back();
    lock.unlock();
    *lease = Lease(this, index);
    return Acquire::kOk;
  }
  if (static_cast<int>(queue_.size()) >= max_waiting_) return Acquire::kQueueFull;
  Waiter me;
  queue_.push_back(&me);
  auto done = [&] { return shutdown_ || me.index >= 0; };
  while (!done()) {
    // Wake up now and then to notice a cancelled call.
    auto slice =
        std::min(deadline, std::chrono::system_clock::now() + std::chrono::milliseconds(50));
    if (me.cv.wait_until(lock, slice, done)) break;
    if (std::chrono::system_clock::now() >= deadline) break;
    if (cancelled) {
      lock.unlock();
      const bool stop = cancelled();
      lock.lock();
      if (stop) break;
    }
  }
  // An extractor handed over is taken even when the wait also timed out, so none is lost.
  if (me.index >= 0) {
    lock.unlock();
    *lease = Lease(this, me.index);
    return Acquire::kOk;
  }
  queue_.erase(std::find(queue_.begin(), queue_.end(), &me));
  return shutdown_ ? Acquire::kShutdown : Acquire::kDeadline;
}

void ExtractorPool::Give(int index) {
  std::lock_guard<std::mutex> lock(mu_);
  if (queue_.empty() || shutdown_) {
    free_.push_back(index);
    return;
  }
  // Straight to the caller that has waited longest, and only that one is woken (no herd of
  // waiters re-checking whose turn it is).
  Waiter* front = queue_.front();
  queue_.pop_front();
  front->index = index;
  front->cv.notify_one();
}

void ExtractorPool::Shutdown() {
  std::lock_guard<std::mutex> lock(mu_);
  shutdown_ = true;
  for (Waiter* w : queue_) w->cv.notify_one();
}

int ExtractorPool::busy() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int>(extractors_.size() - free_.size() + queue_.size());
}

int ExtractorPool::waiting() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int>(queue_.size());
}

}  // namespace bdx
