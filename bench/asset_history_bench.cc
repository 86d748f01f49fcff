// What recording an asset's history adds to each Diagnose (server/asset_history_writer.h):
// median and 90th-percentile time per call, µs, one thread, on a fresh database in /tmp.
//
//   asset_history_bench [--calls N]
//
// Lines printed:
//   queued      HistoryEntryFor (RMS of a 1-s 12 kHz window, the UTC time) + Append: the work
//               the Diagnose thread does (the write itself happens on the writer thread);
//   inline      Database::AppendAssetHistory of one entry (insert + prune, one transaction):
//               what each Diagnose would wait for without the queue;
//   drain       entries per second the writer commits (its batches).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "engine/store/asset_test_util.h"
#include "engine/store/database.h"
#include "server/asset_history_writer.h"

namespace {

using Clock = std::chrono::steady_clock;

double Us(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

void Print(const char* name, std::vector<double> us) {
  std::sort(us.begin(), us.end());
  std::printf("%-8s median %8.2f us  p90 %8.2f us  (%zu calls)\n", name, us[us.size() / 2],
              us[us.size() * 9 / 10], us.size());
}

}  // namespace

int main(int argc, char** argv) {
  int calls = 2000;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--calls") == 0) calls = std::max(10, std::atoi(argv[i + 1]));
  }
  const bdx::testing::ScratchDatabasePath scratch("/tmp", "bdx_asset_history_bench");
  std::unique_ptr<bdx::Database> db;
  if (!bdx::Database::Open(scratch.path(), bdx::DatabaseOptions(), &db).ok() ||
      !db->RegisterAsset(bdx::testing::TestBaseline("bench")).ok()) {
    std::fprintf(stderr, "cannot create %s\n", scratch.path().c_str());
    return 1;
  }
  std::vector<float> window(12000);
  for (size_t i = 0; i < window.size(); ++i) window[i] = static_cast<float>(std::sin(0.1 * i));
  bdx::Diagnosis diagnosis;
  diagnosis.match.location = bdx::Location::kOuterRace;

  std::vector<double> inline_us;
  for (int i = 0; i < calls; ++i) {
    const auto t0 = Clock::now();
    const bdx::AssetHistoryEntry e =
        bdx::HistoryEntryFor("bench", diagnosis, window.data(), window.size(), "bench");
    if (!db->AppendAssetHistory({e}).ok()) return 1;
    inline_us.push_back(Us(t0, Clock::now()));
  }
  std::vector<double> queued_us;
  double drain_s = 0;
  {
    bdx::AssetHistoryWriter writer(db.get(), bdx::AssetHistoryWriterOptions());
    const auto start = Clock::now();
    for (int i = 0; i < calls; ++i) {
      const auto t0 = Clock::now();
      writer.Append(
          bdx::HistoryEntryFor("bench", diagnosis, window.data(), window.size(), "bench"));
      queued_us.push_back(Us(t0, Clock::now()));
    }
    writer.Flush();
    drain_s = Us(start, Clock::now()) / 1e6;
    if (writer.dropped() != 0) std::printf("dropped %lld\n", (long long)writer.dropped());
  }
  Print("queued", queued_us);
  Print("inline", inline_us);
  std::printf("drain    %8.0f entries/s\n", calls / drain_s);
  db.reset();
  return 0;
}
