// The measured machine's background vibration as a coloured random process: an
// autoregressive model fitted to a healthy recording (never to a fault recording), driven by
// seeded white noise. Every simulated row gets this background instead of white noise, so that
// its spectrum, and with it the frequency-domain indices, describe the machine's spectrum
// rather than a flat one (issue 12).
//
//   b(n) = Σ_{k=1}^{p} a_k b(n−k) + g·e(n),  e ~ N(0, 1) from the row's seed
// The coefficients are Yule–Walker (biased autocorrelation, Levinson–Durbin: minimum phase);
// g is set from the coefficients alone so that the process has the requested RMS:
//   var b = g² · Π_{m=1}^{p} 1 / (1 − k_m²),
// k_m the reflection coefficients recovered by the step-down recursion (which also proves the
// filter stable: |k_m| < 1 for every m).
#ifndef BEARINGDX_ENGINE_SIM_BACKGROUND_H_
#define BEARINGDX_ENGINE_SIM_BACKGROUND_H_

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

struct BackgroundFitOptions {
  // AR order range; the order is chosen by AIC (N ln σ_p² + 2p) within it. 64 resolves the
  // narrow lines of a motor's spectrum at 12 kHz (≈ 90 Hz wide peaks) without following the
  // Welch estimator's own ripple.
  int min_order = 8;
  int max_order = 64;
  bool IsValid(std::string* error) const;
};

// Checks that a_1 … a_p form a stable (minimum-phase) AR filter and returns the variance of
// the process it makes from unit-variance white noise, Π 1/(1 − k_m²) (1 for p = 0).
// InvalidArgument naming the first reflection coefficient with |k| ≥ 1 or a non-finite value.
Status ArProcessGain(const std::vector<double>& ar, double* variance_per_unit_innovation);

// Fits the AR background model to a (healthy) record x (mean removed internally).
// InvalidArgument for a record shorter than 16 × max_order samples or a constant one.
Status FitBackgroundAr(const std::vector<double>& x, const BackgroundFitOptions& options,
                       std::vector<double>* ar);

// Fits the AR background to what the record has beyond `model_part` (the simulator's own
// healthy vibration at the same rate): the Welch power spectrum (Hann, `segment` samples, 50 %
// overlap) of the record less that of model_part, floored at floor_fraction of the record's,
// turned into an autocorrelation (inverse FFT) and solved by Levinson–Durbin (AIC order over
// the record's length). Model plus this background then has the record's spectrum in every
// band, instead of the model's share counted twice. *rms_g: the background's RMS, √r(0).
// InvalidArgument for records shorter than `segment` or than 16 × max_order.
Status FitResidualBackgroundAr(const std::vector<double>& record,
                               const std::vector<double>& model_part,
                               const BackgroundFitOptions& options, std::vector<double>* ar,
                               double* rms_g, int segment = 1024, double floor_fraction = 0.01);

// Adds the coloured background of RMS rms_g (the process's RMS, not one realisation's) to
// *signal, drawn from `seed`: deterministic, bit-identical for the same arguments. The filter
// starts from rest and runs `burn_in` samples before the first one kept, so that the start-up
// transient of slowly decaying poles is gone. An empty `ar` gives white noise.
Status AddArBackground(const std::vector<double>& ar, double rms_g, uint64_t seed,
                       std::vector<double>* signal, int burn_in = 4096);

// Standard normal from two 53-bit uniforms of a 64-bit Mersenne twister (Box–Muller):
// portable, unlike std::normal_distribution whose algorithm is up to the library.
class GaussianSource {
 public:
  explicit GaussianSource(uint64_t seed);
  ~GaussianSource();
  GaussianSource(const GaussianSource&) = delete;
  GaussianSource& operator=(const GaussianSource&) = delete;
  double Next();

 private:
  struct Engine;
  Engine* engine_;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_BACKGROUND_H_
