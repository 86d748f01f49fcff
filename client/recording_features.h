// A labelled recording of a manifest reduced to the per-feature median over its windows, with
// the diagnosis feature chain: what `diagctl fidelity` compares with the database and what
// `diagctl calibrate-faults` fits the model to.
#ifndef BEARINGDX_CLIENT_RECORDING_FEATURES_H_
#define BEARINGDX_CLIENT_RECORDING_FEATURES_H_

#include <cmath>
#include <string>
#include <vector>

#include "engine/build/reference_rows.h"
#include "engine/core/bearing.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"
#include "engine/dsp/band_power.h"
#include "engine/dsp/features.h"
#include "engine/io/manifest.h"

namespace bdx {

struct RecordingFeatures {
  double rpm = 0;          // shaft speed used: the file's, else the manifest's, rev/min
  int windows = 0;         // windows whose features went into `median`
  int failed_windows = 0;  // windows the feature chain rejected
  FeatureVector median{};  // per-feature median over the windows (row layout)
  std::vector<FeatureVector> window_features;  // each window's, in order (row layout)
  // Per-band median over the windows of the raw signal's structural band shares
  // (engine/dsp/band_power.h), at the file's own rate; NaN where no window gave them.
  BandShares band_share_median{};
  // Median over the windows of the floor level (engine/dsp/floor_level.h) of the window
  // resampled to the analysis rate, g (the rate database rows are simulated at); NaN when none.
  double floor_median_g = std::nan("");
  // Median over the same windows of their RMS (mean removed), g; NaN when none.
  double rms_median_g = std::nan("");
};

// Reads `entry`'s file from `data_dir` (channel `channel`, the manifest's rate when the file
// carries none), cuts it into windows of window_s and takes the per-feature median.
// The file's error (NotFound, InvalidArgument, ...) with its name; InvalidArgument when there
// is no shaft speed or no whole window.
Status ManifestRecordingFeatures(const ManifestEntry& entry, const std::string& data_dir,
                                 const std::string& channel, double window_s,
                                 const BearingGeometry& bearing, FeatureExtractor* fx,
                                 RecordingFeatures* out);

// The condition database rows of `entry` are simulated at: its location (normal: none), width,
// depth, outer position (the manifest's clock, as OuterPositionAngleDeg) and shaft speed
// `rpm`, named after its file. InvalidArgument for a clock position that does not parse.
Status ManifestReferenceFault(const ManifestEntry& entry, double rpm, ReferenceFault* out);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_RECORDING_FEATURES_H_
