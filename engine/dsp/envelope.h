// Envelope analysis of the enhanced signal (Randall & Antoni 2011) and the strength of the
// bearing's characteristic lines in it.
//
// 1. Band selection (a kurtogram on an FFT filter bank, after Antoni 2007): for the whole band
//    and for bands of 1/2, 1/4, 1/8 and 1/16 of it (stepped by half a width) that stay under
//    the alias-free limit (EnvelopeOptions::max_band_fraction, the whole band cut there), the
//    spectral kurtosis SK = ⟨|z|⁴⟩/⟨|z|²⟩² − 2 of the band's complex envelope z (its FFT bins
//    shifted to baseband, inverse FFT, decimated); the band of highest SK is kept. Bands narrower
//    than the highest envelope frequency searched (+20 %) are not considered, so every line
//    searched survives the band-pass.
// 2. Analytic signal of the band: FFT of y, bins outside the band (and all negative
//    frequencies) zeroed, positive ones doubled, inverse FFT; squared envelope |z(t)|², mean
//    removed; its amplitude spectrum E(f) on a zero-padded FFT (resolution f_s / nfft).
// 3. Line strength of a family with base frequency f and H harmonics: a common relative
//    deviation δ ∈ [−tol, tol] (rolling-element slip, 1–2 %) is searched on a grid fine enough
//    to move the top harmonic by half a bin; for each δ the score is the mean over h of
//    E(h·f·(1+δ)) / B_h, where E at a frequency is the larger of its two neighbouring bins and
//    B_h the median of E in [h f − W_h, h f + W_h] outside the search interval,
//    W_h = max(background_min_hz, background_fraction · h f), the mean weighted by 1/h (the
//    fundamental counts most, so a line of another family that happens to sit near a high
//    harmonic counts little). The best score is the strength:
//    dimensionless, ~1–3 with no line (the maximum of noise over the search interval), and
//    large for a real line. Searching the harmonics with one δ, not each on its own, keeps an
//    unrelated line near one harmonic (3·BPFO lies 0.7 % from 2·BPFI) from counting fully.
//    BPFI sidebands: E at h·BPFI(1+δ*) ± f_r (δ* of the BPFI search) over B of that neighbourhood,
//    averaged over h and both sides.
// 4. Shaft-order combs (ShaftOrderComb, engine/core/signature.h; when asked for). The f_r line
//    strength (tolerance shaft_tolerance) at every integer order m·f_r, m ≥ 2, and every half
//    order (m + ½)·f_r, m ≥ 1, up to the highest race harmonic searched, leaving out the orders
//    within slip_tolerance + shaft_tolerance of a harmonic of BPFO, BPFI or 2×BSF or of a BPFI
//    sideband (the bearing's own lines); the median of the four lowest of each kind is its
//    comb's strength. The low orders, because the impacts' timing jitter smears a comb from the
//    top: jitter σ lowers a line at f by exp(−(2π f σ)²/2) (0.5 ms: 0.78 at 7.5·f_r, 0.34 at
//    15.5·f_r of a 1797-rpm shaft), while a median of four noise lines stays under 3 (the CWRU
//    recordings' half orders: at most 2.4 in any window). A comb reaching shaft_comb_min_ratio
//    stands: the half orders' (impacts every second turn, a looseness, which no bearing defect
//    makes; step f_r / 2) before the integer orders' (impacts every turn, a knock or a rub;
//    step f_r). Then the three race families are searched again with every harmonic within
//    shaft_tolerance (and a bin) of a multiple of the step left out of the weighted mean (a
//    slip δ all of whose harmonics fall there scores nothing): a true race line sits on an
//    order only by a coincidence of geometry and slip and keeps its strength, while the comb's
//    line inside the slip search is dropped. One exception: an inner-race defect modulated at
//    f_r makes an integer comb itself (the CWRU inner-race windows: up to 12), so BPFI keeps the
//    integer orders where its own frequency lies on one (the 6203's 4.95·f_r, 1.3 Hz from 5·f_r
//    at 1500 rpm: a comb and an inner race cannot be told apart in a second there; the 6205's
//    5.415·f_r lies off them).
#ifndef BEARINGDX_ENGINE_DSP_ENVELOPE_H_
#define BEARINGDX_ENGINE_DSP_ENVELOPE_H_

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/dsp/features.h"
#include "engine/dsp/fft.h"

namespace bdx {

struct EnvelopeOptions {
  bool select_band = true;  // band-pass around the highest-SK band; false: whole band
  // Highest frequency a band may reach, as a fraction of the sample rate: fs / 2.56, the
  // alias-free bandwidth of vibration analysers (the anti-alias filter's transition lies
  // between it and fs / 2). Above it a recording holds its own filter's roll-off, where a
  // few strong impacts' high-frequency tails can give a near-empty band the highest spectral
  // kurtosis and a flat envelope spectrum.
  double max_band_fraction = 1 / 2.56;
  int harmonics = 3;                 // harmonics of BPFO, BPFI and 2×BSF combined
  double slip_tolerance = 0.02;      // relative search half-width for BPFO/BPFI/BSF/FTF lines
  double shaft_tolerance = 0.005;    // relative search half-width for the f_r line (rpm is known)
  double background_fraction = 0.1;  // background half-width relative to the line frequency
  double background_min_hz = 10.0;   // smallest background half-width, Hz
  // A shaft-order comb (step 4) stands when the median of its four lowest orders' line
  // strengths reaches this, dimensionless; 0: never (the race lines are read as they are).
  // No line reads 1–3 (the CWRU recordings' half orders: at most 2.4 in any window); a knock
  // every second turn reads 5–12 (envelope_test.cc).
  double shaft_comb_min_ratio = 4.0;
  bool IsValid(std::string* error) const;
};

// Per-thread workspace sized for windows up to max_samples.
class EnvelopeAnalyzer {
 public:
  EnvelopeAnalyzer(size_t max_samples, const EnvelopeOptions& options = {});

  // y: n samples at sample_rate_hz. comb (may be null): the shaft-order combs (step 4).
  void Compute(const double* y, size_t n, double sample_rate_hz, const FaultFrequencies& ff,
               EnvelopeEvidence* out, ShaftOrderComb* comb = nullptr);

  // Of the last Compute: the squared-envelope amplitude spectrum E(k · resolution_hz()),
  // k = 0 … spectrum_size()−1, and the band used, Hz.
  const double* spectrum() const { return env_spectrum_.data(); }
  size_t spectrum_size() const { return spectrum_size_; }
  double resolution_hz() const { return resolution_hz_; }
  double band_low_hz() const { return band_lo_hz_; }
  double band_high_hz() const { return band_hi_hz_; }
  double band_spectral_kurtosis() const { return band_sk_; }

  // Strength of a family of lines (see the file comment); *delta gets the chosen deviation.
  // comb_step_hz > 0: harmonics on its multiples (step 4) are left out.
  double LineStrength(double f_hz, int harmonics, double tolerance, double* delta,
                      double comb_step_hz = 0);
  // E at f over its local background.
  double PointStrength(double f_hz);

 private:
  // Uses half_ (the FFT of the window, nfft points); sets band_lo_bin_, band_hi_bin_.
  void SelectBand(size_t nfft, size_t n, double fs, double min_width_hz);
  double ValueAt(double f_hz) const;
  double Background(double f_hz, double exclude_hz);
  // Step 4 on the spectrum of the last Compute; `lines` its plain race lines.
  void MeasureShaftComb(const FaultFrequencies& ff, const EnvelopeEvidence& lines,
                        ShaftOrderComb* comb);
  // Whether f_hz lies on a multiple (≥ 1) of step_hz, within shaft_tolerance and a bin.
  bool OnComb(double f_hz, double step_hz) const;

  EnvelopeOptions options_;
  size_t max_samples_;
  size_t nfft_max_;
  AlignedVector<double> real_;
  AlignedVector<Complex> half_;
  AlignedVector<Complex> full_;
  AlignedVector<Complex> analytic_;
  std::vector<double> env_spectrum_;
  std::vector<double> scratch_;
  // Step 4 reads the lowest kCombOrdersRead integer and half orders off the bearing's lines,
  // up to order kMaxCombOrder.
  static constexpr size_t kCombOrdersRead = 4;
  static constexpr int kMaxCombOrder = 64;
  std::array<double, kCombOrdersRead> integer_orders_{};
  std::array<double, kCombOrdersRead> half_orders_{};
  size_t spectrum_size_ = 0;
  double resolution_hz_ = 0;
  double band_lo_hz_ = 0, band_hi_hz_ = 0;
  size_t band_lo_bin_ = 0, band_hi_bin_ = 0;  // [lo, hi) in bins of the window's FFT
  double band_sk_ = 0;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_ENVELOPE_H_
