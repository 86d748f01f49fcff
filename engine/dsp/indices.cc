#include "engine/dsp/indices.h"

#include <algorithm>
#include <cmath>

namespace bdx {

void TimeDomainIndices(const double* y, size_t n, double* impulse_factor, double* margin_factor) {
  double peak = 0.0, sum_abs = 0.0, sum_sqrt = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double a = std::fabs(y[i]);
    peak = std::max(peak, a);
    sum_abs += a;
    sum_sqrt += std::sqrt(a);
  }
  const double mean_abs = n ? sum_abs / static_cast<double>(n) : 0.0;
  const double mean_sqrt = n ? sum_sqrt / static_cast<double>(n) : 0.0;
  *impulse_factor = mean_abs > 0.0 ? peak / mean_abs : 0.0;
  *margin_factor = mean_sqrt > 0.0 ? peak / (mean_sqrt * mean_sqrt) : 0.0;
}

IndexCalculator::IndexCalculator(int segment_length)
    : segment_length_(segment_length),
      fft_(static_cast<size_t>(segment_length)),
      frame_(segment_length, 0.0),
      bins_(segment_length / 2 + 1),
      window_(segment_length),
      power_(segment_length / 2 + 1, 0.0),
      amplitude_(segment_length / 2 + 1, 0.0) {
  // Periodic Hann: exact 50 % overlap-add, and a bin-centred tone gives three lines with
  // amplitudes in the ratio ½ : 1 : ½ (the window's DFT is −¼, ½, −¼).
  for (int i = 0; i < segment_length; ++i)
    window_[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / segment_length);
}

Indices IndexCalculator::Compute(const double* y, size_t n) {
  Indices out;
  TimeDomainIndices(y, n, &out.impulse_factor, &out.margin_factor);

  const size_t seg = static_cast<size_t>(segment_length_);
  const size_t hop = seg / 2;
  const size_t bins = seg / 2 + 1;
  std::fill(power_.begin(), power_.end(), 0.0);
  size_t frames = 0;
  auto add_frame = [&](size_t start, size_t len) {
    for (size_t i = 0; i < seg; ++i) frame_[i] = i < len ? y[start + i] * window_[i] : 0.0;
    fft_.Forward(frame_.data(), bins_.data());
    for (size_t k = 0; k < bins; ++k) power_[k] += std::norm(bins_[k]);
    ++frames;
  };
  if (n < seg) {
    add_frame(0, n);
  } else {
    for (size_t start = 0; start + seg <= n; start += hop) add_frame(start, seg);
  }
  const size_t K = seg / 2;
  double sum_s = 0.0, sum_fs = 0.0, sum_f2s = 0.0;
  for (size_t k = 1; k <= K; ++k) {
    const double s = std::sqrt(power_[k] / static_cast<double>(frames));
    amplitude_[k] = s;
    const double f = static_cast<double>(k) / static_cast<double>(K);  // f_k / f_N
    sum_s += s;
    sum_fs += f * s;
    sum_f2s += f * f * s;
  }
  if (sum_s <= 0.0) return out;
  const double centroid = sum_fs / sum_s;  // in units of f_N
  out.mean_frequency = centroid;
  out.rms_ratio = std::sqrt(sum_f2s / sum_s) / centroid;
  const double mean = sum_s / static_cast<double>(K);
  double m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (size_t k = 1; k <= K; ++k) {
    const double d = amplitude_[k] - mean;
    const double d2 = d * d;
    m2 += d2;
    m3 += d2 * d;
    m4 += d2 * d2;
  }
  m2 /= static_cast<double>(K);
  m3 /= static_cast<double>(K);
  m4 /= static_cast<double>(K);
  if (m2 > 0.0) {
    out.spectral_skewness = m3 / std::pow(m2, 1.5);
    out.spectral_kurtosis = m4 / (m2 * m2);
  }
  return out;
}

}  // namespace bdx
