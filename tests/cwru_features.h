// The development recordings (tests/cwru_data.h) cut into 1-s windows and run through the
// feature chain once: what the real-data tests of the shipped database match, in both modes.
#ifndef BEARINGDX_TESTS_CWRU_FEATURES_H_
#define BEARINGDX_TESTS_CWRU_FEATURES_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/dsp/features.h"
#include "engine/io/manifest.h"
#include "engine/io/signal_file.h"  // Recording
#include "engine/store/build.h"

namespace bdx::testing {

// Non-overlapping window length of the real-data tests, s (the diagctl default).
inline constexpr double kCwruWindowS = 1.0;

// Features of one window, extracted once and matched in both modes.
struct WindowFeatures {
  Features features;
  double rpm = 0;  // the file's speed (its RPM variable, else the manifest's), rpm
};

struct FileFeatures {
  ManifestEntry entry;
  std::vector<WindowFeatures> windows;
  int64_t failed = 0;  // windows the chain refused
};

// One development recording of the manifest (from CwruDir()), at the manifest's rate (.mat files
// carry none), and its shaft speed: the file's RPM variable, else the manifest's, rpm.
Status ReadCwruRecording(const ManifestEntry& entry, Recording* rec, double* rpm);

// Reads every file of `manifest` (from CwruDir()) and extracts the features of each window
// for the 6205-2RS. A file or window that fails is reported with ADD_FAILURE and counted.
std::vector<FileFeatures> ExtractAll(const std::vector<ManifestEntry>& manifest);

// The active 6205-2RS build of the database file `source`, loaded from a private copy that is
// removed again (opening migrates and switches to WAL, which must never touch the shipped file).
Status LoadBuildFromCopy(const std::string& source, std::shared_ptr<const Build>* build);

}  // namespace bdx::testing

#endif  // BEARINGDX_TESTS_CWRU_FEATURES_H_
