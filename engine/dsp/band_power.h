// Where a vibration's power lies in frequency: a Welch power spectrum, and the share of its
// power in each of the structural bands (the bands the healthy calibration compares,
// engine/sim/calibration.h). Shares do not depend on the signal's level or sample rate, so a
// recording and a simulated record can be compared directly: an impact excites the structure
// broadband, so a fault recording's shares show which resonances carry the impacts to the
// sensor (`diagctl fidelity`).
#ifndef BEARINGDX_ENGINE_DSP_BAND_POWER_H_
#define BEARINGDX_ENGINE_DSP_BAND_POWER_H_

#include <array>
#include <cstddef>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

// Edges of the structural bands, Hz: 500–1000, 1000–2000, 2000–3000, 3000–4000, 4000–5500.
// Below 500 Hz a machine carries shaft and electrical lines no bearing model holds; 5.5 kHz
// keeps under a 12 kHz recording's anti-alias edge.
inline constexpr int kStructuralBandCount = 5;
inline constexpr std::array<double, kStructuralBandCount + 1> kStructuralBandEdgesHz = {
    500, 1000, 2000, 3000, 4000, 5500};
// Share of the power over 500–5500 Hz in each band (sums to 1).
using BandShares = std::array<double, kStructuralBandCount>;

// All NaN: band shares not known.
BandShares NanBandShares();
// Σ_b min(a_b, b_b): the fraction of power two band-share vectors place alike, in [0, 1] (1:
// the same distribution over the bands); NaN when either holds a NaN.
double BandOverlap(const BandShares& a, const BandShares& b);

// Welch power spectrum of x[0..n): Hann-windowed segments of `segment` samples (a power of
// two), 50 % overlap, each segment's mean removed; psd[k − lo_bin] = mean over segments of
// |X_k|² for bins lo_bin ≤ k ≤ hi_bin < segment / 2 + 1 (bin k at k·fs / segment).
// InvalidArgument when n < segment or the bins are out of order or range.
Status WelchPower(const double* x, size_t n, size_t segment, size_t lo_bin, size_t hi_bin,
                  std::vector<double>* psd);

// The shares of x's power (sampled at fs_hz ≥ 11 kHz) in the structural bands, bin k counted in
// the band with edge_i ≤ f_k < edge_{i+1}, on segments of ≈ 11.7 Hz lines (the power of two
// nearest fs_hz / 11.7: 1024 at 12 kHz, 4096 at 48 kHz). InvalidArgument when fs_hz is too low
// for the top edge, x is shorter than one segment or holds no power in the bands.
Status StructuralBandShares(const double* x, size_t n, double fs_hz, BandShares* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_BAND_POWER_H_
