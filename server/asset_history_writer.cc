#include "server/asset_history_writer.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <utility>
#include <vector>

#include "server/log_safe.h"

namespace bdx {
namespace {

// "2026-12-15T05:30:00.125Z".
std::string UtcNowMillis() {
  const auto now = std::chrono::system_clock::now();
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  const std::time_t s = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[96];  // room for any int in every field: no -Wformat-truncation
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(ms % 1000));
  return buf;
}

}  // namespace

bool AssetHistoryWriterOptions::IsValid(std::string* error) const {
  if (max_queue < 1) {
    *error = "max_queue must be >= 1";
    return false;
  }
  if (max_batch < 1) {
    *error = "max_batch must be >= 1";
    return false;
  }
  if (keep_per_asset < 1) {
    *error = "keep_per_asset must be >= 1";
    return false;
  }
  return true;
}

AssetHistoryEntry HistoryEntryFor(const std::string& asset_id, const Diagnosis& diagnosis,
                                  const float* samples_g, size_t n,
                                  const std::string& database_version) {
  AssetHistoryEntry e;
  e.asset_id = asset_id;
  e.time_utc = UtcNowMillis();
  e.location = diagnosis.match.location;
  e.range_code = diagnosis.match.range_code;
  e.width_mm = diagnosis.match.width_mm;
  e.confidence = diagnosis.match.confidence;
  double sum_sq = 0;
  for (size_t i = 0; i < n; ++i) sum_sq += static_cast<double>(samples_g[i]) * samples_g[i];
  e.rms_g = n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0;
  e.database_version = database_version;
  return e;
}

AssetHistoryWriter::AssetHistoryWriter(Database* db, const AssetHistoryWriterOptions& options)
    : db_(db), options_(options), thread_([this] { Run(); }) {}

AssetHistoryWriter::~AssetHistoryWriter() { Shutdown(); }

void AssetHistoryWriter::Drop(const std::string& asset_id, size_t count, const std::string& why) {
  const int64_t before = dropped_.fetch_add(static_cast<int64_t>(count));
  const int64_t total = before + static_cast<int64_t>(count);
  // The first drop, then one line per kLogEvery more (a replica drops every answer).
  constexpr int64_t kLogEvery = 1000;
  if (before == 0 || before / kLogEvery != total / kLogEvery) {
    spdlog::warn("asset history: {} answer(s) of asset \"{}\" not recorded ({}); {} since start",
                 count, LogSafe(asset_id), why, total);
  }
}

bool AssetHistoryWriter::Append(AssetHistoryEntry entry) {
  const char* why = nullptr;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_) {
      why = "server stopping";
    } else if (queue_.size() >= options_.max_queue) {
      why = "write queue full";
    } else {
      queue_.push_back(std::move(entry));
      ++queued_;
      wake_.notify_one();
      return true;
    }
  }
  Drop(entry.asset_id, 1, why);
  return false;
}

void AssetHistoryWriter::Flush() {
  std::unique_lock<std::mutex> lock(mu_);
  const uint64_t target = queued_;
  done_.wait(lock, [&] { return written_ >= target; });
}

void AssetHistoryWriter::Shutdown() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_ && !thread_.joinable()) return;
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void AssetHistoryWriter::Run() {
  std::vector<AssetHistoryEntry> batch;
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and everything is written
    batch.clear();
    while (!queue_.empty() && batch.size() < options_.max_batch) {
      batch.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
    lock.unlock();
    if (Status s = db_->AppendAssetHistory(batch, options_.keep_per_asset); !s.ok()) {
      Drop(batch.front().asset_id, batch.size(), s.ToString());
    }
    lock.lock();
    written_ += batch.size();
    done_.notify_all();
  }
}

}  // namespace bdx
