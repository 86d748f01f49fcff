// The one entry from a window to an answer: the enhancement chain (engine/dsp/features.h) on
// the window, then the nearest-signature decision (matcher.h) against one loaded build. The
// server, the in-process evaluator and the real-data tests all call it, so that they cannot
// disagree on what a window is answered.
//
// A Diagnoser is const and shares its build and matcher (std::shared_ptr) with any number of
// threads; the per-thread workspace is a FeatureExtractor (its FFT plans and buffers), which the
// caller owns, one per thread (the server's ExtractorPool).
#ifndef BEARINGDX_ENGINE_MATCH_DIAGNOSER_H_
#define BEARINGDX_ENGINE_MATCH_DIAGNOSER_H_

#include <cstddef>
#include <memory>

#include "engine/core/asset_baseline.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"
#include "engine/dsp/features.h"
#include "engine/match/matcher.h"

namespace bdx {

// What the caller knows of the window beyond its samples.
struct DiagnoseQuery {
  double sample_rate_hz = 0;   // of the samples, Hz
  double shaft_speed_rpm = 0;  // > 0
  MatchMode mode = MatchMode::kIndicesAndEnvelope;
  // The window's asset (not owned; null: none). Its AR model prewhitens the window instead of
  // the window's own fit, and its thresholds replace the matcher's (baseline_rule.h).
  const AssetBaseline* baseline = nullptr;
};

// Everything the answer says.
struct Diagnosis {
  Features features;  // the window's indices, envelope evidence, chain diagnostics
  MatchResult match;  // location, size, distance, confidence and why
  // The operating condition of the matched row (its speed, rpm; its extra radial load, N).
  double matched_shaft_speed_rpm = 0;
  double matched_load_n = 0;
};

// How far outside the build's speeds a window may lie, as a fraction of the nearest end of the
// range: the signatures of a row change with speed (impact energy, line spacing against the
// ring modes), so a window much faster or slower than every row has no signature to match.
// 5 % covers a motor's slip between no load and full load around a nominal speed.
inline constexpr double kSpeedMarginFraction = 0.05;

class Diagnoser {
 public:
  // `matcher` (non-null) holds the build; the window is analysed for that build's bearing.
  explicit Diagnoser(std::shared_ptr<const Matcher> matcher);

  // Features of the window with `workspace`, then the decision. InvalidArgument for a window
  // the chain refuses (naming the field), as FeatureExtractor::Extract and Matcher::Match;
  // FailedPrecondition, naming the build's speed range, for a speed more than
  // kSpeedMarginFraction outside it (never a silent match against rows of another speed).
  Status Diagnose(const float* samples_g, size_t n, const DiagnoseQuery& query,
                  FeatureExtractor* workspace, Diagnosis* out) const;
  Status Diagnose(const double* samples_g, size_t n, const DiagnoseQuery& query,
                  FeatureExtractor* workspace, Diagnosis* out) const;
  // The decision alone, for features already computed with this build's bearing (a window
  // answered in both modes is analysed once).
  Status Decide(const Features& features, const DiagnoseQuery& query, Diagnosis* out) const;

  // The build's slowest and fastest condition, rpm.
  double min_speed_rpm() const { return min_rpm_; }
  double max_speed_rpm() const { return max_rpm_; }
  const Build& build() const { return matcher_->build(); }
  const Matcher& matcher() const { return *matcher_; }

 private:
  template <typename Sample>
  Status DiagnoseSamples(const Sample* samples_g, size_t n, const DiagnoseQuery& query,
                         FeatureExtractor* workspace, Diagnosis* out) const;

  // OK, or FailedPrecondition for a speed outside the build's range and its margin.
  Status CheckSpeedCovered(double shaft_speed_rpm) const;
  // The decision on out->features, for a speed CheckSpeedCovered has passed.
  Status DecideCovered(const DiagnoseQuery& query, Diagnosis* out) const;

  std::shared_ptr<const Matcher> matcher_;
  double min_rpm_ = 0, max_rpm_ = 0;  // over the build's conditions with rows
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_MATCH_DIAGNOSER_H_
