#include "engine/dsp/wideband.h"

#include <algorithm>
#include <cmath>

#include "engine/dsp/stats.h"

namespace bdx {

bool WidebandOptions::IsValid(std::string* error) const {
  if (!(max_rate_hz == 0 || (max_rate_hz >= 2000.0 && max_rate_hz <= 1e6))) {
    *error = "wideband max_rate_hz must be 0 (off) or in [2000, 1e6] Hz";
    return false;
  }
  if (!(max_duration_s >= 0.1 && max_duration_s <= 600)) {
    *error = "wideband max_duration_s must be in [0.1, 600] s";
    return false;
  }
  if (!(min_rate_ratio > 1.0 && std::isfinite(min_rate_ratio))) {
    *error = "wideband min_rate_ratio must be > 1";
    return false;
  }
  return ar.IsValid(error) && envelope.IsValid(error);
}

WidebandAnalyzer::WidebandAnalyzer(const WidebandOptions& options, double analysis_rate_hz)
    : options_(options), analysis_rate_hz_(analysis_rate_hz) {}

WidebandAnalyzer::~WidebandAnalyzer() = default;

double WidebandAnalyzer::RateFor(double fs) const {
  if (!(options_.max_rate_hz > 0) || !(fs >= options_.min_rate_ratio * analysis_rate_hz_)) {
    return 0;
  }
  const double k = std::ceil(fs / options_.max_rate_hz * (1 - 1e-12));
  const double rate = fs / std::max(1.0, k);
  return rate >= options_.min_rate_ratio * analysis_rate_hz_ ? rate : 0;
}

void WidebandAnalyzer::Reserve(size_t m) {
  if (m <= capacity_) return;
  capacity_ = m;
  if (!resample_ws_) resample_ws_ = std::make_unique<ResampleWorkspace>();
  signal_.assign(m, 0.0);
  residual_.assign(m, 0.0);
  ar_ = std::make_unique<ArModel>(m, options_.ar.max_order);
  envelope_ = std::make_unique<EnvelopeAnalyzer>(m, options_.envelope);
}

template <typename T>
void WidebandAnalyzer::ComputeImpl(const T* samples, size_t n, double fs,
                                   const FaultFrequencies& ff, WidebandEvidence* out) {
  *out = WidebandEvidence();
  const double rate = RateFor(fs);
  if (rate == 0) return;
  n = std::min(n, static_cast<size_t>(options_.max_duration_s * fs));
  const size_t m = rate == fs ? n : Resampler::OutputLength(n, fs, rate);
  if (m < 64) return;  // shorter than FeatureExtractor accepts at any rate
  Reserve(m);
  if (rate == fs) {
    std::copy(samples, samples + n, signal_.begin());
  } else {
    resampler_.Resample(samples, n, fs, rate, signal_.data(), resample_ws_.get());
  }
  ar_->Fit(signal_.data(), m, options_.ar);
  const size_t ne = ar_->Residual(signal_.data(), m, residual_.data());
  out->kurtosis_residual = Kurtosis(residual_.data(), ne);
  envelope_->Compute(residual_.data(), ne, rate, ff, &out->lines, &out->shaft_comb);
  out->band_low_hz = envelope_->band_low_hz();
  out->band_high_hz = envelope_->band_high_hz();
  out->sample_rate_hz = rate;
}

void WidebandAnalyzer::Compute(const float* samples, size_t n, double fs,
                               const FaultFrequencies& ff, WidebandEvidence* out) {
  ComputeImpl(samples, n, fs, ff, out);
}

void WidebandAnalyzer::Compute(const double* samples, size_t n, double fs,
                               const FaultFrequencies& ff, WidebandEvidence* out) {
  ComputeImpl(samples, n, fs, ff, out);
}

}  // namespace bdx
