// The enhancement chain of the paper (§6) as one per-thread object:
//   window (any rate) → resample to the analysis rate → AR residual → EVA deconvolution
//   → six dimensionless indices + envelope evidence.
// Contract shared with the database, the matcher and the server: keep these names.
// The stages, each documented in its own header: resampler.h (Kaiser-windowed sinc, any
// ratio), ar.h (Yule–Walker/Levinson, AIC or residual-kurtosis order), eva.h (Jelonnek &
// Kammeyer eigenvector algorithm, iterative length), indices.h (the six indices' formulas),
// envelope.h (kurtogram band, squared-envelope spectrum, line strengths); fft.h (FFTW plans).
#ifndef BEARINGDX_ENGINE_DSP_FEATURES_H_
#define BEARINGDX_ENGINE_DSP_FEATURES_H_

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/core/limits.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"

namespace bdx {

struct FeatureOptions {
  // Rate every window is analysed at, Hz. 12 kHz: the CWRU fault records and the database.
  double analysis_rate_hz = 12000.0;
  // Longest window accepted, samples at the analysis rate (10 s at 12 kHz): buffers are sized
  // for it once, so Extract never allocates after construction.
  size_t max_samples = 120000;
  // Shortest window accepted, s: fewer than ~20 shaft turns at 1800 rpm cannot resolve lines.
  double min_duration_s = 0.1;
  // AR order search range and criterion.
  int ar_min_order = 4;
  int ar_max_order = 60;
  enum class ArCriterion { kAic, kResidualKurtosis } ar_criterion = ArCriterion::kResidualKurtosis;
  // EVA equalizer length candidates (the paper chooses it iteratively) and iterations.
  int eva_min_length = 8;
  int eva_max_length = 64;
  int eva_max_iterations = 30;
  double eva_tolerance = 1e-6;  // stop when 1 − |f_k · f_{k−1}| falls below this
  // Stop EVA iterating at one length when an iteration raises the kurtosis by less than this.
  double eva_kurtosis_tolerance = 3e-3;
  // Doubling the EVA length must raise the output kurtosis by more than this fraction.
  double eva_min_kurtosis_gain = 0.02;
  // AR kurtosis scan: every ar_coarse_step-th order, then ±ar_coarse_step around the best
  // (only with ar_kurtosis_tolerance_se 0).
  int ar_coarse_step = 4;
  // The smallest AR order whose residual kurtosis is within this many standard errors
  // (√(24 / N)) of the best is chosen (ArOptions::kurtosis_tolerance_se): stable where the
  // kurtosis is flat over the orders. 0: the plain maximum.
  double ar_kurtosis_tolerance_se = 1.0;
  // Welch segment for the frequency-domain indices, samples at the analysis rate (power of 2).
  int spectrum_segment = 1024;
  // Envelope: band-pass around the highest spectral-kurtosis band before demodulating.
  bool envelope_band_select = true;
  // Envelope: relative search half-width for the bearing lines (rolling-element slip).
  double envelope_slip_tolerance = 0.02;
  // Envelope lines above the analysis band (engine/dsp/wideband.h): a window recorded at
  // least wideband_min_rate_ratio × analysis_rate_hz is analysed once more at up to
  // wideband_max_rate_hz, Hz (an integer decimation of its rate), for its lines only
  // (Features::wideband). wideband_max_rate_hz 0 turns it off (the database's rows are
  // featurised with it off: they are never read).
  double wideband_max_rate_hz = 64000.0;
  double wideband_min_rate_ratio = 1.5;
  // Longest stretch of a window the wideband lines are read from, s (its start).
  double wideband_max_duration_s = 2.0;
  // Shaft speed range accepted, rpm (engine/core/limits.h).
  double min_shaft_speed_rpm = limits::kMinShaftSpeedRpm;
  double max_shaft_speed_rpm = limits::kMaxShaftSpeedRpm;
  // Input sample rates accepted, Hz (resampled to analysis_rate_hz; engine/core/limits.h).
  double min_sample_rate_hz = limits::kMinSampleRateHz;
  double max_sample_rate_hz = limits::kMaxSampleRateHz;

  bool IsValid(std::string* error) const;
};

// One per thread. Construct once (plans and buffers are allocated here), call Extract many
// times; Extract allocates nothing (except to build an error message, and the wideband
// buffers on the first window recorded above wideband_min_rate_ratio × the analysis rate and
// on each longer one: wideband.h). Not thread-safe; create one per worker. Invalid options make
// every Extract return InvalidArgument("options: …").
struct ArOptions;        // engine/dsp/ar.h
struct EvaOptions;       // engine/dsp/eva.h
struct EnvelopeOptions;  // engine/dsp/envelope.h
struct WidebandOptions;  // engine/dsp/wideband.h
// The options of each stage a FeatureExtractor with `o` runs (for tools that drive the stages
// one by one, e.g. bench/chain_bench --stages).
ArOptions MakeArOptions(const FeatureOptions& o);
EvaOptions MakeEvaOptions(const FeatureOptions& o);
EnvelopeOptions MakeEnvelopeOptions(const FeatureOptions& o);
WidebandOptions MakeWidebandOptions(const FeatureOptions& o);

class FeatureExtractor {
 public:
  explicit FeatureExtractor(const FeatureOptions& options = {});
  ~FeatureExtractor();
  FeatureExtractor(const FeatureExtractor&) = delete;
  FeatureExtractor& operator=(const FeatureExtractor&) = delete;

  // samples: acceleration in g at sample_rate_hz; shaft_speed_rpm > 0.
  // InvalidArgument (naming the field) for empty, too short/long, non-finite input, bad rate.
  Status Extract(const float* samples, size_t n, double sample_rate_hz, double shaft_speed_rpm,
                 const BearingGeometry& bearing, Features* out);
  Status Extract(const double* samples, size_t n, double sample_rate_hz, double shaft_speed_rpm,
                 const BearingGeometry& bearing, Features* out);

  // Extract with a fixed prewhitening model instead of the window's own AR fit:
  // `ar_coefficients` a_1…a_p at the analysis rate (an asset's healthy baseline, FitArModel);
  // Features::ar_order is then p. InvalidArgument as Extract, and for an empty model or one
  // of at least a quarter of the window's length.
  Status ExtractWithArModel(const float* samples, size_t n, double sample_rate_hz,
                            double shaft_speed_rpm, const BearingGeometry& bearing,
                            const std::vector<double>& ar_coefficients, Features* out);
  Status ExtractWithArModel(const double* samples, size_t n, double sample_rate_hz,
                            double shaft_speed_rpm, const BearingGeometry& bearing,
                            const std::vector<double>& ar_coefficients, Features* out);
  // The chain's AR step alone: the window resampled to the analysis rate and fitted with the
  // options' order range and criterion; a_1…a_p into *ar_coefficients. InvalidArgument as
  // Extract (the speed is checked too, so a window this refuses Extract refuses as well).
  Status FitArModel(const float* samples, size_t n, double sample_rate_hz, double shaft_speed_rpm,
                    std::vector<double>* ar_coefficients);

  const FeatureOptions& options() const;

  // The enhanced (AR-EVA) signal of the last successful Extract, at the analysis rate.
  const double* enhanced() const;
  size_t enhanced_size() const;

  // Views of the intermediate signals of the last successful Extract, valid until the next
  // Extract; nothing is copied (engine/dsp/evidence.h copies a bounded excerpt on request).
  // All null/0 before the first successful Extract or with invalid options.
  struct Trace {
    double sample_rate_hz = 0;  // the analysis rate, Hz
    // The resampled window, g.
    const double* input = nullptr;
    size_t input_size = 0;
    // AR residual, g, and EVA output. Both end where the input ends: residual[i] belongs to
    // input[i + input_size - residual_size], enhanced[i] to input[i + input_size -
    // enhanced_size] (the equaliser's own delay, under eva_max_length samples, remains).
    const double* residual = nullptr;
    size_t residual_size = 0;
    const double* enhanced = nullptr;
    size_t enhanced_size = 0;
    // Squared-envelope amplitude spectrum, bin k at k * envelope_resolution_hz, and the band
    // demodulated, Hz (engine/dsp/envelope.h).
    const double* envelope_spectrum = nullptr;
    size_t envelope_spectrum_size = 0;
    double envelope_resolution_hz = 0;
    double band_low_hz = 0;
    double band_high_hz = 0;
    // Welch amplitude spectrum of the enhanced signal, line k = 1 ... spectrum_lines at
    // k * spectrum_resolution_hz in spectrum[k - 1] (engine/dsp/indices.h).
    const double* spectrum = nullptr;
    size_t spectrum_lines = 0;
    double spectrum_resolution_hz = 0;
    // The squared-envelope amplitude spectrum of the wideband lines (Features::wideband,
    // engine/dsp/wideband.h), bin k at k * wideband_envelope_resolution_hz, when the last
    // Extract analysed its window there; null/0 otherwise.
    const double* wideband_envelope_spectrum = nullptr;
    size_t wideband_envelope_spectrum_size = 0;
    double wideband_envelope_resolution_hz = 0;
  };
  Trace trace() const;

 private:
  // Extract with `ar_coefficients` (null: the window's own fit), for either sample type.
  template <typename T>
  Status ExtractWithModel(const T* samples, size_t n, double sample_rate_hz, double shaft_speed_rpm,
                          const BearingGeometry& bearing,
                          const std::vector<double>* ar_coefficients, Features* out);

  struct Impl;
  std::unique_ptr<Impl> impl_;  // null when the options were invalid
  FeatureOptions options_;      // only when impl_ is null
  std::string invalid_options_error_;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_FEATURES_H_
