// Band-limited resampling from any rate to any rate (e.g. 48 kHz, 25.6 kHz, 20 kHz → 12 kHz).
//
// Design: a Kaiser-windowed sinc low-pass evaluated at the exact fractional position of every
// output sample (arbitrary, even irrational, ratios), i.e. a polyphase filter with a
// continuum of phases, tabulated finely and linearly interpolated. With T the period of the
// LOWER of the two rates and τ = (t_out − t_in)/T:
//   h(τ) = 2f_c · sinc(2f_c τ) · w_Kaiser(τ / Z),  |τ| ≤ Z,
//   y(m) = (1/s) Σ_k x(k) h((m·r − k)/s),  r = f_in/f_out (input samples per output),
//                                        s = max(r, 1) (stretch of the kernel when decimating),
// f_c = (p + 1)/4 cycles per T (midway between the passband edge p·Nyquist and Nyquist),
// Kaiser β and half-length Z from the stopband attenuation A (Kaiser's formulas):
//   β = 0.1102 (A − 8.7),  2Z = (A − 7.95) / (2.285 · 2π · Δ),  Δ = (1 − p)/2 cycles per T.
// So the output band [0, p·Nyquist_low] is flat to ~1e−4, and everything at or above the lower
// Nyquist is attenuated by ≥ A dB before it could alias. Samples outside the input are taken
// as zero (a short fade at the two ends, ~Z output samples).
#ifndef BEARINGDX_ENGINE_DSP_RESAMPLER_H_
#define BEARINGDX_ENGINE_DSP_RESAMPLER_H_

#include <cstddef>
#include <string>
#include <vector>

namespace bdx {

struct ResamplerOptions {
  // Passband edge as a fraction of the lower Nyquist (0.85 at 12 kHz: flat to 5.1 kHz).
  double passband_fraction = 0.85;
  // Attenuation at and above the lower Nyquist, dB.
  double stopband_attenuation_db = 80.0;
  // Kernel table resolution, entries per T (linear interpolation error ~ -95 dB at 256).
  int table_resolution = 256;
  bool IsValid(std::string* error) const;
};

// Per-thread tap tables for one rational ratio f_in/f_out = P/q (q ≤ 1024): output m uses
// phase m mod q, so the kernel is evaluated q·taps times per ratio instead of once per tap
// and output, and the inner loop becomes a plain (SIMD) dot product. Buffers are sized once.
class ResampleWorkspace {
 public:
  // capacity: most doubles the tap tables may take (q · taps per phase); ratios that need more
  // fall back to direct evaluation.
  explicit ResampleWorkspace(size_t capacity = 1 << 17) : taps_(capacity) { base_.reserve(1024); }

 private:
  friend class Resampler;
  std::vector<double> taps_;  // phase φ's taps at [φ·per_phase, (φ+1)·per_phase)
  std::vector<long> base_;    // ⌊φ·P/q⌋ per phase
  double in_rate_hz_ = 0, out_rate_hz_ = 0;
  long period_in_ = 0;  // P: input samples per q outputs
  int phases_ = 0;      // q; 0 = no table (direct evaluation)
  int half_taps_ = 0;   // J: taps run from centre − J to centre + J
};

// Immutable after construction: one instance may serve many threads.
class Resampler {
 public:
  explicit Resampler(const ResamplerOptions& options = {});

  // Number of output samples for n input samples: floor((n − 1) · f_out / f_in) + 1.
  static size_t OutputLength(size_t n, double in_rate_hz, double out_rate_hz);

  // Writes OutputLength(n, ...) samples to out (caller-sized). Output sample m is at time
  // m / out_rate_hz, the first input at time 0. Allocates nothing.
  void Resample(const double* in, size_t n, double in_rate_hz, double out_rate_hz,
                double* out) const;
  void Resample(const float* in, size_t n, double in_rate_hz, double out_rate_hz,
                double* out) const;
  // The same through phase tables kept in `ws` (rebuilt when the rates change, without
  // allocating); identical output up to rounding, several times faster.
  void Resample(const double* in, size_t n, double in_rate_hz, double out_rate_hz, double* out,
                ResampleWorkspace* ws) const;
  void Resample(const float* in, size_t n, double in_rate_hz, double out_rate_hz, double* out,
                ResampleWorkspace* ws) const;

  // Kernel half-length Z in periods of the lower rate.
  int half_length() const { return half_length_; }

 private:
  template <typename T>
  void ResampleImpl(const T* in, size_t n, double in_rate_hz, double out_rate_hz,
                    double* out) const;
  template <typename T>
  void ResamplePolyphase(const T* in, size_t n, double in_rate_hz, double out_rate_hz, double* out,
                         ResampleWorkspace* ws) const;
  // Fills ws for the ratio; false when it is not rational with q ≤ 1024 or does not fit.
  bool BuildPhases(double in_rate_hz, double out_rate_hz, ResampleWorkspace* ws) const;
  // h(|τ|) by linear interpolation of the table; 0 outside the support.
  double KernelAt(double tau_abs) const;
  ResamplerOptions options_;
  int half_length_ = 0;
  std::vector<double> table_;  // h(i / table_resolution), i = 0 … Z·resolution + 1
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_RESAMPLER_H_
