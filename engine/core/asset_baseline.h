// An asset's healthy baseline: what one machine's own healthy vibration looks like, recorded
// once (diagctl asset register) and used for every later window of that asset. The rule that
// derives it from healthy windows is engine/match/baseline_rule.h; the store keeps it in the
// assets tables (migrations/0006_assets.sql).
#ifndef BEARINGDX_ENGINE_CORE_ASSET_BASELINE_H_
#define BEARINGDX_ENGINE_CORE_ASSET_BASELINE_H_

#include <array>
#include <string>
#include <vector>

#include "engine/core/signature.h"

namespace bdx {

// A robust summary of one feature over the baseline's healthy windows.
struct FeatureSpread {
  double median = 0;
  // Median absolute deviation from the median, scaled by 1.4826 (= σ for Gaussian values).
  double mad = 0;
  // 99th percentile (linear interpolation between order statistics; the largest value when
  // there are fewer than 100 windows).
  double p99 = 0;
};

// Features summarised by a baseline: the 12 row features (signature.h layout) and then the
// AR residual's kurtosis.
inline constexpr int kBaselineFeatureCount = kRowFeatureCount + 1;
// Names of those features, in that order ("impulse_factor", ..., "shaft", "kurtosis_residual").
const std::array<const char*, kBaselineFeatureCount>& BaselineFeatureNames();

struct AssetBaseline {
  std::string asset_id;          // the user's name for the machine, e.g. "pump-7"
  std::string bearing;           // resolved designation, e.g. "6205-2RS"
  std::string database_version;  // build whose chain and speed range accepted the baseline
  double sample_rate_hz = 0;     // of the baseline recording, Hz
  double shaft_speed_rpm = 0;    // of the baseline recording, rpm
  double window_s = 0;           // length of each baseline window, s
  int windows = 0;               // healthy windows the distributions are over
  // Of those, the windows the global thresholds answer with a defect: more than none says the
  // machine may not have been healthy when recorded (its thresholds are lifted over them).
  int flagged_windows = 0;
  // The prewhitening model fitted on the baseline, a_1 … a_p at the analysis rate
  // (engine/dsp/ar.h sign convention). It replaces each window's own AR fit.
  std::vector<double> ar_coefficients;
  // Per feature (BaselineFeatureNames order), computed with that AR model.
  std::array<FeatureSpread, kBaselineFeatureCount> features{};
  // Detection thresholds of this asset (engine/match/baseline_rule.h): the AR residual
  // kurtosis above which a window is impulsive, and the BPFO/BPFI/2×BSF line ratio that
  // counts as a fault line.
  double detection_kurtosis = 0;
  double envelope_line_min_ratio = 0;
  std::string created_utc;  // ISO 8601, set by the store
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_CORE_ASSET_BASELINE_H_
