// The paper's six dimensionless indices (§6.2), computed on the enhanced (AR-EVA) signal y.
//
// Time domain, on y(n), n = 0 … N−1:
//   impulse factor  I = max|y| / mean|y|                 (π/2 for a sine, ~3.7–4.5 for 1 s of
//                                                          Gaussian noise at 12 kHz)
//   margin factor   M = max|y| / (mean √|y|)²            (1.7188 for a sine)
// Both are ratios of quantities of the same dimension: independent of the amplitude scale
// (g or m/s²), and of the sample rate as long as the peaks are resolved.
//
// Frequency domain, on the amplitude spectrum s_k = √P_k, k = 1 … K, P the Welch average of
// Hann-windowed periodograms of `segment_length` samples with 50 % overlap, line k at
// f_k = k·f_s / segment_length, K = segment_length / 2 (DC dropped: the mean carries no fault
// information and y is zero-mean anyway). With f_N = f_s / 2 the analysis Nyquist:
//   mean frequency      F_c = (Σ f_k s_k / Σ s_k) / f_N      ∈ (0, 1]  (spectral centroid)
//   RMS ratio           F_r = √(Σ f_k² s_k / Σ s_k) / (Σ f_k s_k / Σ s_k)   ≥ 1
//   spectral skewness   S = Σ (s_k − s̄)³ / (K σ_s³)
//   spectral kurtosis   κ = Σ (s_k − s̄)⁴ / (K σ_s⁴),  σ_s² = Σ (s_k − s̄)² / K
// (Lei et al.'s p14/p15 on the line values; the centroid and RMS frequency are the standard
// spectral moments.) Why these choices: dividing the centroid by f_N and the RMS frequency by
// the centroid makes both dimensionless; the line-value moments are invariant to any scaling
// of s. A fixed segment length fixes K and the line spacing in units of f_N, so the four
// values do not depend on the window duration (they converge as it grows) and, because every
// window is first resampled to the analysis rate, not on the recording's rate either. Shaft
// speed cannot be normalised away here: the indices describe the resonance band's shape,
// which is a property of the structure, not of the speed (the database holds rows per speed).
#ifndef BEARINGDX_ENGINE_DSP_INDICES_H_
#define BEARINGDX_ENGINE_DSP_INDICES_H_

#include <cstddef>
#include <vector>

#include "engine/dsp/features.h"
#include "engine/dsp/fft.h"

namespace bdx {

// Time-domain pair only (no workspace needed).
void TimeDomainIndices(const double* y, size_t n, double* impulse_factor, double* margin_factor);

// Per-thread workspace for the Welch spectrum.
class IndexCalculator {
 public:
  // segment_length: Welch segment, samples (power of two; 1024 at 12 kHz = 11.7 Hz lines).
  explicit IndexCalculator(int segment_length = 1024);

  // y: n ≥ 16 samples at the analysis rate (shorter than a segment: one zero-padded segment).
  Indices Compute(const double* y, size_t n);

  // The amplitude spectrum s_1 … s_K of the last Compute (K = segment_length / 2).
  const double* amplitude_spectrum() const { return amplitude_.data() + 1; }
  int lines() const { return segment_length_ / 2; }

 private:
  int segment_length_;
  RealFft fft_;
  AlignedVector<double> frame_;
  AlignedVector<Complex> bins_;
  std::vector<double> window_;
  std::vector<double> power_;
  std::vector<double> amplitude_;  // index 0 = DC, unused
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_INDICES_H_
