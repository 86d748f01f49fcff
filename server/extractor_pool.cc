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
  if (free_.empty()) {
    if (waiting_ >= max_waiting_) return Acquire::kQueueFull;
    ++waiting_;
    bool ready = false;
    while (true) {
      // Wake up now and then to notice a cancelled call.
      auto slice =
          std::min(deadline, std::chrono::system_clock::now() + std::chrono::milliseconds(50));
      ready = cv_.wait_until(lock, slice, [&] { return shutdown_ || !free_.empty(); });
      if (ready || std::chrono::system_clock::now() >= deadline) break;
      if (cancelled) {
        lock.unlock();
        bool stop = cancelled();
        lock.lock();
        if (stop) break;
      }
    }
    --waiting_;
    if (shutdown_) return Acquire::kShutdown;
    if (!ready) return Acquire::kDeadline;
  }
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
  cv_.notify_one();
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
  return static_cast<int>(extractors_.size() - free_.size()) + waiting_;
}

int ExtractorPool::waiting() const {
  std::lock_guard<std::mutex> lock(mu_);
  return waiting_;
}

}  // namespace bdx
