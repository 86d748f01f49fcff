// How an asset's healthy baseline (engine/core/asset_baseline.h) is derived from the features
// of its healthy windows, and the thresholds it sets.
//
// Distributions. Per feature (BaselineFeatureNames), over the baseline's windows: the median,
// the MAD (median absolute deviation, ×1.4826) and the 99th percentile p99 (linear
// interpolation between order statistics, so the largest value below 100 windows).
//
// Thresholds. The global thresholds (MatcherOptions) are set so that no healthy machine we
// know crosses them; a machine whose own healthy windows come closer than a margin to them
// would raise false alarms, so the asset's threshold is lifted above its healthy values,
// never lowered below the global one:
//   detection_kurtosis      = max(global detection_kurtosis,
//                                 3 + kurtosis_margin × (p99(residual kurtosis) − 3))
//   envelope_line_min_ratio = max(global envelope_line_min_ratio,
//                                 line_margin × p99(max(BPFO, BPFI, 2×BSF line ratio)))
// The kurtosis margin scales the excess over Gaussian (3), the only part a machine adds; a
// line ratio is a ratio to the background (1: no line) and is scaled as it is. A global
// threshold of 0 (that test off) stays 0. With the defaults a CWRU-like healthy machine
// (κ ≈ 3.2, lines ≈ 2–3) keeps the global 3.5 and 6; one with κ = 3.6 in health gets 3.9.
#ifndef BEARINGDX_ENGINE_MATCH_BASELINE_RULE_H_
#define BEARINGDX_ENGINE_MATCH_BASELINE_RULE_H_

#include <string>
#include <vector>

#include "engine/core/asset_baseline.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"
#include "engine/match/matcher.h"

namespace bdx {

struct BaselineRuleOptions {
  // Fewest healthy windows a baseline may have: fewer give no spread worth the name.
  int min_windows = 3;
  // Factor on the healthy p99 of the AR residual's excess kurtosis (κ − 3), ≥ 1.
  double kurtosis_margin = 1.5;
  // Factor on the healthy p99 of the strongest fault line (BPFO, BPFI, 2×BSF ratio), ≥ 1.
  double line_margin = 1.25;
  bool IsValid(std::string* error) const;
};

// Median, scaled MAD and p99 of `values` (all zero when empty).
FeatureSpread ComputeSpread(std::vector<double> values);

// The threshold rule of the file comment: max(global, offset + margin × (p99 − offset)), or 0
// when global is 0 (offset: 3 for the kurtosis, 0 for a line ratio).
double LiftedThreshold(double global, double healthy_p99, double margin, double offset = 0);

// Fills out->features, detection_kurtosis and envelope_line_min_ratio (and windows) from the
// features of the healthy windows (computed with the asset's AR model); the other fields of
// *out are the caller's. InvalidArgument for invalid options or fewer than min_windows
// windows (the message says how many were given and needed).
Status DeriveBaseline(const std::vector<Features>& healthy, const MatcherOptions& global,
                      const BaselineRuleOptions& options, AssetBaseline* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_MATCH_BASELINE_RULE_H_
