#include "tests/cwru_features.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <utility>

#include "client/windowing.h"
#include "engine/core/bearing.h"
#include "engine/io/signal_file.h"
#include "engine/store/database.h"
#include "tests/cwru_data.h"

namespace bdx::testing {

Status ReadCwruRecording(const ManifestEntry& entry, Recording* rec, double* rpm) {
  ReadOptions ro;
  ro.sample_rate_hz = entry.sample_rate_hz;  // .mat files carry no rate: the manifest's
  BDX_RETURN_IF_ERROR(ReadSignalFile(CwruFile(entry.file), ro, rec));
  *rpm = rec->shaft_speed_rpm > 0 ? rec->shaft_speed_rpm : entry.rpm;
  return Status::Ok();
}

std::vector<FileFeatures> ExtractAll(const std::vector<ManifestEntry>& manifest) {
  BearingGeometry bearing;
  EXPECT_TRUE(FindBearing("6205-2RS", &bearing).ok());
  FeatureExtractor fx;
  std::vector<FileFeatures> out;
  for (const ManifestEntry& e : manifest) {
    FileFeatures ff;
    ff.entry = e;
    Recording rec;
    double rpm = 0;
    const Status s = ReadCwruRecording(e, &rec, &rpm);
    EXPECT_TRUE(s.ok()) << s.ToString();
    if (!s.ok()) continue;
    for (const WindowSpan& w : CutWindows(rec.samples_g.size(), rec.sample_rate_hz, kCwruWindowS)) {
      WindowFeatures wf;
      wf.rpm = rpm;
      const Status st = fx.Extract(rec.samples_g.data() + w.start, w.length, rec.sample_rate_hz,
                                   rpm, bearing, &wf.features);
      EXPECT_TRUE(st.ok()) << e.file << ": " << st.ToString();
      if (st.ok()) {
        ff.windows.push_back(wf);
      } else {
        ++ff.failed;
      }
    }
    out.push_back(std::move(ff));
  }
  return out;
}

Status LoadBuildFromCopy(const std::string& source, std::shared_ptr<const Build>* build) {
  namespace fs = std::filesystem;
  static std::atomic<int> counter{0};
  const fs::path copy =
      fs::path(::testing::TempDir()) /
      ("bdx_shipped_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".db");
  std::error_code ec;
  fs::copy_file(source, copy, fs::copy_options::overwrite_existing, ec);
  if (ec) return Status::IoError("copying " + source + ": " + ec.message());
  Status s;
  {
    DatabaseOptions o;
    o.create_if_missing = false;
    std::unique_ptr<Database> db;
    s = Database::Open(copy.string(), o, &db);
    if (s.ok()) s = Build::LoadActive(db.get(), "6205-2RS", build);
  }  // closed before the copy (and its -wal, -shm) goes
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(copy.string() + suffix, ec);
  return s;
}

}  // namespace bdx::testing
