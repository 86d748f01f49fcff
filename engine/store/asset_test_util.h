// Test helpers for the assets tables: a valid baseline to store, and a database file of its
// own per test (the store, history-writer and bench code share them).
#ifndef BEARINGDX_ENGINE_STORE_ASSET_TEST_UTIL_H_
#define BEARINGDX_ENGINE_STORE_ASSET_TEST_UTIL_H_

#include <unistd.h>

#include <filesystem>
#include <string>

#include "engine/core/asset_baseline.h"

namespace bdx::testing {

// A small valid baseline of a 6205-2RS at 1797 rpm (every feature finite).
inline AssetBaseline TestBaseline(const std::string& id) {
  AssetBaseline b;
  b.asset_id = id;
  b.bearing = "6205-2RS";
  b.database_version = "v1";
  b.sample_rate_hz = 48000;
  b.shaft_speed_rpm = 1797;
  b.window_s = 1;
  b.windows = 10;
  b.flagged_windows = 2;
  b.ar_coefficients = {0.1, -1.0 / 3.0, 2.5e-7};
  for (int k = 0; k < kBaselineFeatureCount; ++k) b.features[k] = {k + 0.5, 0.1 * k, k + 1.0};
  b.detection_kurtosis = 3.5;
  b.envelope_line_min_ratio = 6;
  return b;
}

// "<dir>/<stem>_<pid>.db", with any file of that name (and its WAL) removed now and by
// the destructor.
class ScratchDatabasePath {
 public:
  ScratchDatabasePath(const std::string& dir, const std::string& stem)
      : path_(dir + "/" + stem + "_" + std::to_string(::getpid()) + ".db") {
    Remove();
  }
  ~ScratchDatabasePath() { Remove(); }
  ScratchDatabasePath(const ScratchDatabasePath&) = delete;
  ScratchDatabasePath& operator=(const ScratchDatabasePath&) = delete;
  const std::string& path() const { return path_; }

 private:
  void Remove() {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + suffix);
  }
  std::string path_;
};

}  // namespace bdx::testing

#endif  // BEARINGDX_ENGINE_STORE_ASSET_TEST_UTIL_H_
