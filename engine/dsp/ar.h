// Autoregressive (linear prediction) model and its whitening filter (paper §6.1).
//
//   x(n) = Σ_{k=1}^{p} a_k x(n−k) + e(n)
// Coefficients by Yule–Walker: the biased autocorrelation r(k) = (1/N) Σ x(n) x(n+k) of the
// mean-removed window, computed with one FFT pair, solved for every order 1…p_max at once by
// the Levinson–Durbin recursion (O(p_max²)); the biased estimate keeps every fitted model
// minimum phase (stable). The residual e(n) — what the predictor cannot explain — removes the
// deterministic part (shaft, gear, resonance colouring) and keeps impacts and noise.
//
// Order selection (ArCriterion):
//   kAic:              p minimising AIC(p) = N ln σ_p² + 2p (σ_p² from Levinson, free);
//   kResidualKurtosis: p maximising the kurtosis of e(n) (Sawalhi & Randall 2007). Orders are
//                      scanned coarse-to-fine: every `coarse_step`-th order, then every order
//                      within ±coarse_step of the best. The candidates' residuals come from
//                      one pass of the lattice (prediction-error) filter with Levinson's
//                      reflection coefficients, 2N multiply-adds per order, instead of a
//                      direct-form filter of N·p for each (the same residuals up to rounding).
//                      With ArOptions::kurtosis_tolerance_se > 0 (the default) every order is
//                      scanned and the smallest order within that many standard errors of the
//                      best kurtosis is chosen instead: a flat curve gives a stable order.
#ifndef BEARINGDX_ENGINE_DSP_AR_H_
#define BEARINGDX_ENGINE_DSP_AR_H_

#include <cstddef>
#include <string>
#include <vector>

#include "engine/dsp/fft.h"

namespace bdx {

enum class ArCriterion { kAic, kResidualKurtosis };

struct ArOptions {
  int min_order = 4;   // smallest order tried
  int max_order = 60;  // largest order tried (capped at N/8 for short windows)
  ArCriterion criterion = ArCriterion::kResidualKurtosis;
  // Coarse grid step of the kurtosis scan; 1 scans every order. Used only when
  // kurtosis_tolerance_se is 0.
  int coarse_step = 4;
  // kResidualKurtosis: orders whose residual kurtosis lies within this many standard errors of
  // the best one are taken as equally good, and the smallest of them is chosen (the
  // one-standard-error rule, Hastie, Tibshirani & Friedman 2009, §7.10). The standard error is
  // a Gaussian sample's, √(24 / N). Where a window holds no clear impacts its kurtosis curve
  // over the orders is flat within that error, and the plain maximum picks an order by the
  // estimate's noise: two copies of one recording (12 kHz, and 48 kHz brought back to 12 kHz)
  // got orders 4 and 20 and BPFO lines of 8.7 and 1.3 (the 0.007-inch ball recording at 1 hp,
  // window 0: tests/resampled_recordings_test.cc prints it with this set to 0).
  // 0: the plain maximum over the coarse-to-fine scan (Sawalhi & Randall 2007). ≥ 0.
  double kurtosis_tolerance_se = 1.0;
  bool IsValid(std::string* error) const;
};

// Levinson–Durbin recursion. r: autocorrelation r(0…max_order). Fills
// a_table[p·(max_order+1) + k], k = 1…p, with the order-p coefficients (in the sign convention
// above) and sigma2[p] with the order-p prediction error variance, p = 0…max_order. Returns
// the highest order reached (less than max_order only if the recursion hit a singular R).
int LevinsonDurbin(const double* r, int max_order, double* a_table, double* sigma2);

// The residual of a fixed model a[0…p−1] = a_1…a_p (fitted on other data, e.g. an asset's
// healthy baseline) on the window x, centred by the window's own mean x̄:
// e(n) = (x(n) − x̄) − Σ a_k (x(n−k) − x̄), n = p … N−1, the filter of ArModel::Residual.
// Writes e to e (capacity N) and returns its length N − p (0 when N ≤ p).
size_t FixedArResidual(const double* a, int p, const double* x, size_t n, double* e);

// Per-thread workspace: buffers for windows up to max_samples are allocated here; Fit and
// Residual allocate nothing.
class ArModel {
 public:
  ArModel(size_t max_samples, int max_order);

  // Fits the window (n ≤ max_samples, n > 16) and selects the order by options.criterion.
  void Fit(const double* x, size_t n, const ArOptions& options);

  // Writes the residual e(n), n = p … N−1, of the fitted model to e (capacity N); returns its
  // length N − p. x is the same window given to Fit (its mean is removed internally).
  size_t Residual(const double* x, size_t n, double* e) const;

  int order() const { return order_; }
  // a_1 … a_p of the chosen order.
  const double* coefficients() const { return &a_table_[order_ * (max_order_ + 1) + 1]; }
  // Prediction error variance of order p (0 ≤ p ≤ fitted max), units of x².
  double noise_variance(int p) const { return sigma2_[p]; }
  // Criterion value of the chosen order: AIC, or the residual kurtosis.
  double criterion_value() const { return criterion_value_; }

 private:
  // Kurtosis of the order-p residual of the centred window for p = 1 … hi into kurtosis_[p].
  void LatticeKurtosis(size_t n, int hi);

  size_t max_samples_;
  int max_order_;
  int order_ = 0;
  int fitted_max_ = 0;
  double mean_ = 0;
  double criterion_value_ = 0;
  AlignedVector<double> centred_;  // x − mean, zero-padded to the FFT size
  AlignedVector<Complex> spectrum_;
  AlignedVector<double> autocorr_;
  std::vector<double> a_table_;
  std::vector<double> sigma2_;
  std::vector<double> forward_;   // lattice forward error f_p(n) (the order-p residual)
  std::vector<double> backward_;  // lattice backward error b_p(n)
  std::vector<double> kurtosis_;  // residual kurtosis by order
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_AR_H_
