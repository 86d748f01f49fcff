#include "engine/dsp/ar.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "engine/dsp/simd.h"
#include "engine/dsp/stats.h"

namespace bdx {

bool ArOptions::IsValid(std::string* error) const {
  if (min_order < 1) {
    *error = "ar min_order must be >= 1";
    return false;
  }
  if (max_order < min_order || max_order > 1000) {
    *error = "ar max_order must be in [min_order, 1000]";
    return false;
  }
  if (coarse_step < 1) {
    *error = "ar coarse_step must be >= 1";
    return false;
  }
  if (!(kurtosis_tolerance_se >= 0 && std::isfinite(kurtosis_tolerance_se))) {
    *error = "ar kurtosis_tolerance_se must be finite and >= 0";
    return false;
  }
  return true;
}

namespace {

// Levinson–Durbin with the table's row stride given (≥ max_order + 1).
int Levinson(const double* r, int max_order, int stride, double* a_table, double* sigma2) {
  std::fill(a_table, a_table + static_cast<size_t>(stride) * (max_order + 1), 0.0);
  sigma2[0] = r[0];
  if (!(r[0] > 0.0)) return 0;
  for (int p = 1; p <= max_order; ++p) {
    const double* prev = a_table + static_cast<ptrdiff_t>(p - 1) * stride;
    double* cur = a_table + static_cast<ptrdiff_t>(p) * stride;
    // Reflection coefficient k_p = (r(p) − Σ_{j<p} a_j r(p−j)) / σ²_{p−1}.
    double acc = r[p];
    for (int j = 1; j < p; ++j) acc -= prev[j] * r[p - j];
    const double k = acc / sigma2[p - 1];
    cur[p] = k;
    for (int j = 1; j < p; ++j) cur[j] = prev[j] - k * prev[p - j];
    sigma2[p] = sigma2[p - 1] * (1.0 - k * k);
    if (!(sigma2[p] > 0.0) || std::fabs(k) >= 1.0) {
      // Perfectly predictable (e.g. a pure sum of sines): keep the last valid order.
      sigma2[p] = sigma2[p - 1];
      std::copy(prev, prev + stride, cur);
      return p - 1;
    }
  }
  return max_order;
}

}  // namespace

int LevinsonDurbin(const double* r, int max_order, double* a_table, double* sigma2) {
  return Levinson(r, max_order, max_order + 1, a_table, sigma2);
}

namespace {

using simd::Load;
using simd::Sum;
using simd::V8;

// e[i] = (x[i+p] − μ) − Σ_{k=1}^{p} a_k (x[i+p−k] − μ), i < len, each term subtracted in turn
// (a[1…p]). 32 outputs at a time stay in registers over the taps; every e[i] goes through the
// same operations in the same order as the plain loop, so the blocking does not change it.
BDX_MULTIVERSION
void WhitenInto(const double* x, size_t len, int p, const double* a, double mean, double* e) {
  size_t i = 0;
  for (; i + 32 <= len; i += 32) {
    const double* xi = x + i + p;
    V8 e0 = Load(xi) - mean, e1 = Load(xi + 8) - mean, e2 = Load(xi + 16) - mean,
       e3 = Load(xi + 24) - mean;
    for (int k = 1; k <= p; ++k) {
      const double ak = a[k];
      const double* src = xi - k;
      e0 -= ak * (Load(src) - mean);
      e1 -= ak * (Load(src + 8) - mean);
      e2 -= ak * (Load(src + 16) - mean);
      e3 -= ak * (Load(src + 24) - mean);
    }
    std::memcpy(e + i, &e0, sizeof(e0));
    std::memcpy(e + i + 8, &e1, sizeof(e1));
    std::memcpy(e + i + 16, &e2, sizeof(e2));
    std::memcpy(e + i + 24, &e3, sizeof(e3));
  }
  for (size_t j = i; j < len; ++j) e[j] = x[j + p] - mean;
  for (int k = 1; k <= p; ++k) {
    const double ak = a[k];
    const double* src = x + p - k;
    for (size_t j = i; j < len; ++j) e[j] -= ak * (src[j] - mean);
  }
}

// One lattice stage in place over samples lo … n−1 (see ArModel::LatticeKurtosis), from the
// top down so that b[i − 1] is read before it is overwritten; raw_sums[0 … 3] ← Σ f, Σ f², Σ f³,
// Σ f⁴ of the new forward error over the same samples (for its kurtosis, in the same pass).
BDX_MULTIVERSION
void LatticeStage(double* f, double* b, size_t lo, size_t n, double k, double* raw_sums) {
  V8 vector_sums[4] = {};
  size_t i = n;
  for (; i >= lo + 8;) {
    i -= 8;
    const V8 fo = Load(f + i), bo = Load(b + i - 1);
    const V8 fn = fo - k * bo, bn = bo - k * fo;
    std::memcpy(f + i, &fn, sizeof(fn));
    std::memcpy(b + i, &bn, sizeof(bn));
    simd::AddPowerSums(fn, vector_sums);
  }
  double sums[4];
  for (int p = 0; p < 4; ++p) sums[p] = Sum(vector_sums[p]);
  while (i > lo) {
    --i;
    const double fo = f[i], bo = b[i - 1];
    const double fn = fo - k * bo;
    f[i] = fn;
    b[i] = bo - k * fo;
    simd::AddPowerSums(fn, sums);
  }
  std::copy(sums, sums + 4, raw_sums);
}

}  // namespace

ArModel::ArModel(size_t max_samples, int max_order)
    : max_samples_(max_samples), max_order_(max_order) {
  const size_t nfft = NextPowerOfTwo(max_samples + max_order + 1);
  PrepareFftPlans(nfft);
  centred_.assign(nfft, 0.0);
  spectrum_.assign(nfft / 2 + 1, Complex());
  autocorr_.assign(nfft, 0.0);
  a_table_.assign(static_cast<size_t>(max_order + 1) * (max_order + 1), 0.0);
  sigma2_.assign(max_order + 1, 0.0);
  forward_.assign(max_samples, 0.0);
  backward_.assign(max_samples, 0.0);
  kurtosis_.assign(max_order + 1, 0.0);
}

void ArModel::LatticeKurtosis(size_t n, int hi) {
  // Order 0: f_0 = b_0 = x. Order p (reflection coefficient k_p = a_p,p), for n ≥ p:
  //   f_p(n) = f_{p−1}(n) − k_p b_{p−1}(n−1),  b_p(n) = b_{p−1}(n−1) − k_p f_{p−1}(n),
  // and f_p(n), n = p … N−1, is e(n) of the order-p predictor. In place, high n first (so
  // b(n−1) is still of order p−1 when read), 8 samples at a time.
  double* f = forward_.data();
  double* b = backward_.data();
  std::copy(centred_.begin(), centred_.begin() + n, f);
  std::copy(centred_.begin(), centred_.begin() + n, b);
  for (int p = 1; p <= hi; ++p) {
    double raw_sums[4];
    LatticeStage(f, b, static_cast<size_t>(p), n, a_table_[p * (max_order_ + 1) + p], raw_sums);
    kurtosis_[p] = KurtosisFromRawSums(raw_sums, n - p);
  }
}

void ArModel::Fit(const double* x, size_t n, const ArOptions& options) {
  n = std::min(n, max_samples_);
  mean_ = Mean(x, n);
  // Biased autocorrelation by Wiener–Khinchin; zero padding ≥ N + p_max avoids wrap-around.
  const size_t nfft = NextPowerOfTwo(n + max_order_ + 1);
  const RealFft fft(nfft);  // a cached plan (PrepareFftPlans in the constructor)
  for (size_t i = 0; i < n; ++i) centred_[i] = x[i] - mean_;
  std::fill(centred_.begin() + n, centred_.begin() + nfft, 0.0);
  fft.Forward(centred_.data(), spectrum_.data());
  for (size_t k = 0; k < nfft / 2 + 1; ++k) spectrum_[k] = Complex(std::norm(spectrum_[k]), 0.0);
  fft.Inverse(spectrum_.data(), autocorr_.data());
  const double scale = 1.0 / (static_cast<double>(nfft) * static_cast<double>(n));
  const int p_cap = std::min<int>({max_order_, options.max_order, static_cast<int>(n / 8)});
  for (int k = 0; k <= p_cap; ++k) autocorr_[k] *= scale;

  fitted_max_ = Levinson(autocorr_.data(), p_cap, max_order_ + 1, a_table_.data(), sigma2_.data());

  const int lo = std::min(std::max(1, options.min_order), fitted_max_);
  const int hi = fitted_max_;
  if (hi < 1) {
    order_ = 0;
    criterion_value_ = 0;
    return;
  }
  if (options.criterion == ArCriterion::kAic) {
    double best = std::numeric_limits<double>::infinity();
    for (int p = lo; p <= hi; ++p) {
      const double aic = static_cast<double>(n) * std::log(sigma2_[p]) + 2.0 * p;
      if (aic < best) {
        best = aic;
        order_ = p;
      }
    }
    criterion_value_ = best;
    return;
  }
  LatticeKurtosis(n, hi);
  if (options.kurtosis_tolerance_se > 0) {
    const double best = *std::max_element(kurtosis_.begin() + lo, kurtosis_.begin() + hi + 1);
    const double floor =
        best - options.kurtosis_tolerance_se * std::sqrt(24.0 / static_cast<double>(n));
    order_ = lo;
    while (kurtosis_[order_] < floor) ++order_;
    criterion_value_ = kurtosis_[order_];
    return;
  }
  double best = -1.0;
  int best_p = lo;
  auto evaluate = [&](int p) {
    const double k = kurtosis_[p];
    if (k > best) {
      best = k;
      best_p = p;
    }
  };
  const int step = std::max(1, options.coarse_step);
  for (int p = lo; p <= hi; p += step) evaluate(p);
  if (step > 1) {
    const int centre = best_p;
    for (int p = std::max(lo, centre - step + 1); p <= std::min(hi, centre + step - 1); ++p)
      if (p != centre) evaluate(p);
  }
  order_ = best_p;
  criterion_value_ = best;
}

size_t ArModel::Residual(const double* x, size_t n, double* e) const {
  n = std::min(n, max_samples_);
  if (n <= static_cast<size_t>(order_)) return 0;
  // The fitted mean is subtracted on the fly, so any window may be filtered by this model.
  const size_t len = n - order_;
  WhitenInto(x, len, order_, coefficients() - 1, mean_, e);
  return len;
}

size_t FixedArResidual(const double* a, int p, const double* x, size_t n, double* e) {
  if (p < 0 || n <= static_cast<size_t>(p)) return 0;
  const size_t len = n - static_cast<size_t>(p);
  WhitenInto(x, len, p, a - 1, Mean(x, n), e);
  return len;
}

}  // namespace bdx
