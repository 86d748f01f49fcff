// Appends assets' diagnoses to their history (Database::AppendAssetHistory) from a background
// thread, so that Diagnose never waits on SQLite: Append only queues, and the writer commits
// what is queued in batches, one transaction each (pruned to the newest entries per asset in
// the same transaction).
//
// Bounded: when max_queue entries wait (SQLite stalled far behind the answers), Append drops
// the entry rather than block or grow; every dropped entry (and every entry of a batch whose
// write failed, as every write of a read-only replica does) is counted in dropped() and
// logged as a warning naming the asset (the first, then one line per 1000), so a gap in a
// history is never silent. Shutdown writes everything queued before it returns.
#ifndef BEARINGDX_SERVER_ASSET_HISTORY_WRITER_H_
#define BEARINGDX_SERVER_ASSET_HISTORY_WRITER_H_

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "engine/match/diagnoser.h"
#include "engine/store/database.h"

namespace bdx {

struct AssetHistoryWriterOptions {
  // Entries waiting to be written, at most; past it Append drops (see the file comment).
  // 100000 entries ≈ 20 MB, minutes of answers at the server's top rate.
  size_t max_queue = 100000;
  // Entries per transaction, at most.
  size_t max_batch = 512;
  // History kept per asset, newest first (Database::AppendAssetHistory).
  int keep_per_asset = Database::kAssetHistoryKeep;
  bool IsValid(std::string* error) const;
};

// The history entry of one answered window of `asset_id` (time: now, UTC with ms; rms: of
// the samples, g).
AssetHistoryEntry HistoryEntryFor(const std::string& asset_id, const Diagnosis& diagnosis,
                                  const float* samples_g, size_t n,
                                  const std::string& database_version);

class AssetHistoryWriter {
 public:
  // `db` is not owned and must outlive the writer. Options must pass IsValid.
  AssetHistoryWriter(Database* db, const AssetHistoryWriterOptions& options);
  ~AssetHistoryWriter();  // Shutdown
  AssetHistoryWriter(const AssetHistoryWriter&) = delete;
  AssetHistoryWriter& operator=(const AssetHistoryWriter&) = delete;

  // Queues the entry; never blocks on the database. False (and counted in dropped()) when the
  // queue is full or the writer is shut down.
  bool Append(AssetHistoryEntry entry);
  // Waits until every entry queued before the call has been written (or dropped).
  void Flush();
  // Writes what is queued, then stops the thread; later Appends are dropped.
  void Shutdown();
  // Entries appended but never written, since construction.
  int64_t dropped() const { return dropped_.load(); }

 private:
  void Run();
  void Drop(const std::string& asset_id, size_t count, const std::string& why);

  Database* db_;
  AssetHistoryWriterOptions options_;
  std::mutex mu_;
  std::condition_variable wake_;  // the writer: entries queued or stopping
  std::condition_variable done_;  // Flush: written_ advanced
  std::deque<AssetHistoryEntry> queue_;
  uint64_t queued_ = 0;   // entries ever accepted
  uint64_t written_ = 0;  // of those, entries whose write ended (committed or failed)
  bool stopping_ = false;
  std::atomic<int64_t> dropped_{0};
  std::thread thread_;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_ASSET_HISTORY_WRITER_H_
