// Turns a RegisterAssetRequest's healthy windows into an asset's baseline, on the server
// (which has the chain and the active builds):
//   1. the id and every window are checked (validation.h; one rate and one speed for all);
//   2. the AR model: the chain's AR step (FeatureExtractor::FitArModel) on the windows joined
//      back into one recording, up to the longest window the extractor takes;
//   3. every window is analysed with that model (Diagnoser, query.baseline), which refuses a
//      speed the active build of the bearing does not serve (FAILED_PRECONDITION naming its
//      range, as Diagnose answers), and the distributions and thresholds follow
//      engine/match/baseline_rule.h (INVALID_ARGUMENT for too few windows); the windows the
//      global thresholds would answer with a defect are counted (flagged_windows).
#ifndef BEARINGDX_SERVER_ASSET_REGISTRATION_H_
#define BEARINGDX_SERVER_ASSET_REGISTRATION_H_

#include <memory>

#include "bearingdx/v1/assets.pb.h"
#include "engine/core/asset_baseline.h"
#include "engine/core/status.h"
#include "engine/dsp/features.h"
#include "engine/match/baseline_rule.h"
#include "engine/match/matcher.h"
#include "server/validation.h"

namespace bdx {

// Longest asset id, characters.
inline constexpr size_t kMaxAssetIdLength = 128;

// OK for 1 … kMaxAssetIdLength printable ASCII characters without spaces; else
// InvalidArgument saying so.
Status ValidateAssetId(const std::string& id);

// Checks the id and the request's windows (step 1; the bearing is the caller's to resolve,
// DatabaseRegistry::ResolveBearing). Errors name the window: "baseline[3]: window.samples[17]
// is NaN ...".
Status ValidateBaselineWindows(const bearingdx::v1::RegisterAssetRequest& request,
                               const WindowLimits& limits);

// Steps 2–3 with `matcher` (the active build of the request's bearing) and `workspace` (a
// worker's extractor), after ValidateBaselineWindows. Fills every field of *out but
// created_utc.
Status ComputeBaseline(const bearingdx::v1::RegisterAssetRequest& request,
                       std::shared_ptr<const Matcher> matcher, const BaselineRuleOptions& rule,
                       FeatureExtractor* workspace, AssetBaseline* out);

}  // namespace bdx

#endif  // BEARINGDX_SERVER_ASSET_REGISTRATION_H_
