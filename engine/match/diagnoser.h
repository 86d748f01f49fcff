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
};

// Everything the answer says.
struct Diagnosis {
  Features features;  // the window's indices, envelope evidence, chain diagnostics
  MatchResult match;  // location, size, distance, confidence and why
  // The operating condition of the matched row (its speed, rpm; its extra radial load, N).
  double matched_shaft_speed_rpm = 0;
  double matched_load_n = 0;
};

class Diagnoser {
 public:
  // `matcher` (non-null) holds the build; the window is analysed for that build's bearing.
  explicit Diagnoser(std::shared_ptr<const Matcher> matcher) : matcher_(std::move(matcher)) {}

  // Features of the window with `workspace`, then the decision. InvalidArgument for a window
  // the chain refuses (naming the field), as FeatureExtractor::Extract and Matcher::Match.
  Status Diagnose(const float* samples_g, size_t n, const DiagnoseQuery& query,
                  FeatureExtractor* workspace, Diagnosis* out) const;
  Status Diagnose(const double* samples_g, size_t n, const DiagnoseQuery& query,
                  FeatureExtractor* workspace, Diagnosis* out) const;
  // The decision alone, for features already computed with this build's bearing (a window
  // answered in both modes is analysed once).
  Status Decide(const Features& features, const DiagnoseQuery& query, Diagnosis* out) const;

  const Build& build() const { return matcher_->build(); }
  const Matcher& matcher() const { return *matcher_; }

 private:
  template <typename Sample>
  Status DiagnoseSamples(const Sample* samples_g, size_t n, const DiagnoseQuery& query,
                         FeatureExtractor* workspace, Diagnosis* out) const;

  std::shared_ptr<const Matcher> matcher_;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_MATCH_DIAGNOSER_H_
