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
  if (!free_.empty() && queue_.empty()) return TakeLocked(std::move(lock), lease);
  if (static_cast<int>(queue_.size()) >= max_waiting_) return Acquire::kQueueFull;
  const uint64_t ticket = next_ticket_++;
  queue_.push_back(ticket);
  auto my_turn = [&] { return shutdown_ || (!free_.empty() && queue_.front() == ticket); };
  bool ready = false;
  while (true) {
    // Wake up now and then to notice a cancelled call.
    auto slice =
        std::min(deadline, std::chrono::system_clock::now() + std::chrono::milliseconds(50));
    ready = cv_.wait_until(lock, slice, my_turn);
    if (ready || std::chrono::system_clock::now() >= deadline) break;
    if (cancelled) {
      lock.unlock();
      bool stop = cancelled();
      lock.lock();
      if (stop) break;
    }
  }
  queue_.erase(std::find(queue_.begin(), queue_.end(), ticket));
  if (shutdown_) return Acquire::kShutdown;
  if (!ready) {
    cv_.notify_all();  // the caller behind this one may now be at the front
    return Acquire::kDeadline;
  }
  return TakeLocked(std::move(lock), lease);
}

ExtractorPool::Acquire ExtractorPool::TakeLocked(std::unique_lock<std::mutex> lock, Lease* lease) {
  int index = free_.back();
  free_.pop_back();
  lock.unlock();
  *lease = Lease(this, index);
  return Acquire::kOk;
}

void ExtractorPool::Give(int index) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    free_.push_back(index);
  }
  cv_.notify_all();  // only the caller at the front of the queue may take it
}

void ExtractorPool::Shutdown() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    shutdown_ = true;
  }
  cv_.notify_all();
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
