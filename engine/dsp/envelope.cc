#include "engine/dsp/envelope.h"

#include <algorithm>
#include <cmath>

namespace bdx {

bool EnvelopeOptions::IsValid(std::string* error) const {
  if (harmonics < 1 || harmonics > 10) {
    *error = "envelope harmonics must be in [1, 10]";
    return false;
  }
  if (!(slip_tolerance >= 0.0 && slip_tolerance < 0.2)) {
    *error = "envelope slip_tolerance must be in [0, 0.2)";
    return false;
  }
  if (!(shaft_tolerance >= 0.0 && shaft_tolerance < 0.2)) {
    *error = "envelope shaft_tolerance must be in [0, 0.2)";
    return false;
  }
  if (!(max_band_fraction > 0.0 && max_band_fraction <= 0.5)) {
    *error = "envelope max_band_fraction must be in (0, 0.5]";
    return false;
  }
  if (!(background_fraction > 0.0 && background_fraction < 1.0)) {
    *error = "envelope background_fraction must be in (0, 1)";
    return false;
  }
  if (!(background_min_hz > 0.0)) {
    *error = "envelope background_min_hz must be > 0";
    return false;
  }
  if (!(shaft_comb_min_ratio >= 0.0 && std::isfinite(shaft_comb_min_ratio))) {
    *error = "envelope shaft_comb_min_ratio must be finite and >= 0 (0: off)";
    return false;
  }
  return true;
}

EnvelopeAnalyzer::EnvelopeAnalyzer(size_t max_samples, const EnvelopeOptions& options)
    : options_(options), max_samples_(max_samples) {
  nfft_max_ = NextPowerOfTwo(std::max<size_t>(max_samples, 16));
  PrepareFftPlans(nfft_max_);
  real_.assign(nfft_max_, 0.0);
  half_.assign(nfft_max_ / 2 + 1, Complex());
  full_.assign(nfft_max_, Complex());
  analytic_.assign(nfft_max_, Complex());
  env_spectrum_.assign(nfft_max_ / 2 + 1, 0.0);
  scratch_.assign(nfft_max_ / 2 + 1, 0.0);
}

void EnvelopeAnalyzer::SelectBand(size_t nfft, size_t n, double fs, double min_width_hz) {
  const size_t half_bins = nfft / 2;
  band_lo_bin_ = 1;
  band_hi_bin_ = half_bins;  // exclusive
  if (!options_.select_band) return;
  const double df = fs / static_cast<double>(nfft);
  // Spectral kurtosis of one band: the band's bins, shifted to baseband, give its complex
  // envelope decimated to a rate of M·df (M = NextPowerOfTwo(bins)); only the part covering the
  // n real samples (not the zero padding) is used.
  auto band_sk = [&](size_t lo, size_t hi) {
    const size_t nb = hi - lo;
    const size_t M = NextPowerOfTwo(std::max<size_t>(nb, 16));
    std::fill(full_.begin(), full_.begin() + M, Complex());
    for (size_t k = 0; k < nb; ++k) full_[k] = half_[lo + k];
    ComplexFft(M).Inverse(full_.data(), analytic_.data());
    const size_t used = std::max<size_t>(
        8, static_cast<size_t>(static_cast<double>(M) * static_cast<double>(n) / nfft));
    double m2 = 0.0, m4 = 0.0;
    for (size_t t = 0; t < used && t < M; ++t) {
      const double p = std::norm(analytic_[t]);
      m2 += p;
      m4 += p * p;
    }
    return m2 > 0.0 ? static_cast<double>(used) * m4 / (m2 * m2) - 2.0 : 0.0;
  };
  // The alias-free limit, exclusive; never so low that no band is as wide as min_width_hz.
  const auto limit = static_cast<size_t>(options_.max_band_fraction * static_cast<double>(nfft));
  const size_t top = std::clamp<size_t>(
      limit, std::min(half_bins, static_cast<size_t>(std::ceil(min_width_hz / df)) + 1), half_bins);
  band_hi_bin_ = top;
  double best = band_sk(1, top);  // whole band
  for (size_t div : {2u, 4u, 8u, 16u}) {
    const size_t width = half_bins / div;
    if (static_cast<double>(width) * df < min_width_hz || width < 16) continue;
    for (size_t lo = 0; lo + width <= top; lo += width / 2) {
      const double sk = band_sk(std::max<size_t>(lo, 1), lo + width);
      if (sk > best) {
        best = sk;
        band_lo_bin_ = std::max<size_t>(lo, 1);
        band_hi_bin_ = lo + width;
      }
    }
  }
  band_sk_ = best;
}

void EnvelopeAnalyzer::Compute(const double* y, size_t n, double fs, const FaultFrequencies& ff,
                               EnvelopeEvidence* out, ShaftOrderComb* comb) {
  *out = EnvelopeEvidence();
  if (comb != nullptr) *comb = ShaftOrderComb();
  n = std::min(n, max_samples_);
  spectrum_size_ = 0;
  if (n < 16) return;
  const int H = options_.harmonics;
  const double top_line =
      H * std::max({ff.bpfi_hz, ff.bpfo_hz, 2.0 * ff.bsf_hz}) * (1.0 + options_.slip_tolerance) +
      ff.shaft_hz;

  const size_t nfft = NextPowerOfTwo(n);
  const RealFft rfft(nfft);
  const ComplexFft cfft(nfft);
  std::copy(y, y + n, real_.begin());
  std::fill(real_.begin() + n, real_.begin() + nfft, 0.0);
  rfft.Forward(real_.data(), half_.data());
  const double df = fs / static_cast<double>(nfft);
  // The squared envelope of a band of width B holds frequencies up to B: keep bands at least
  // as wide as the highest line searched plus its background.
  SelectBand(nfft, n, fs, top_line * 1.2 + options_.background_min_hz);
  band_lo_hz_ = static_cast<double>(band_lo_bin_) * df;
  band_hi_hz_ = static_cast<double>(band_hi_bin_) * df;
  // Analytic signal of the band: positive in-band frequencies doubled, everything else zero.
  std::fill(full_.begin(), full_.begin() + nfft, Complex());
  for (size_t k = band_lo_bin_; k < band_hi_bin_; ++k) full_[k] = 2.0 * half_[k];
  cfft.Inverse(full_.data(), analytic_.data());
  const double inv = 1.0 / static_cast<double>(nfft);
  double mean = 0.0;
  for (size_t t = 0; t < n; ++t) {
    real_[t] = std::norm(analytic_[t]) * inv * inv;
    mean += real_[t];
  }
  mean /= static_cast<double>(n);
  for (size_t t = 0; t < n; ++t) real_[t] -= mean;
  std::fill(real_.begin() + n, real_.begin() + nfft, 0.0);
  rfft.Forward(real_.data(), half_.data());
  spectrum_size_ = nfft / 2 + 1;
  resolution_hz_ = df;
  for (size_t k = 0; k < spectrum_size_; ++k)
    // |X| as √(re² + im²): std::abs's overflow-safe hypot costs ~0.07 ms a window here, and
    // these magnitudes are far from overflow.
    env_spectrum_[k] = std::sqrt(std::norm(half_[k])) / static_cast<double>(n);
  env_spectrum_[0] = 0.0;

  double delta = 0.0;
  out->bpfo = LineStrength(ff.bpfo_hz, H, options_.slip_tolerance, &delta);
  out->bpfi = LineStrength(ff.bpfi_hz, H, options_.slip_tolerance, &delta);
  double side = 0.0;
  int count = 0;
  for (int h = 1; h <= H; ++h)
    for (int sign : {-1, 1}) {
      const double f = h * ff.bpfi_hz * (1.0 + delta) + sign * ff.shaft_hz;
      const double s = PointStrength(f);
      if (s > 0.0) {
        side += s;
        ++count;
      }
    }
  out->bpfi_sidebands = count ? side / count : 0.0;
  out->bsf2 = LineStrength(2.0 * ff.bsf_hz, H, options_.slip_tolerance, &delta);
  out->ftf = LineStrength(ff.ftf_hz, 1, options_.slip_tolerance, &delta);
  out->shaft = LineStrength(ff.shaft_hz, 1, options_.shaft_tolerance, &delta);
  if (comb != nullptr) MeasureShaftComb(ff, *out, comb);
}

void EnvelopeAnalyzer::MeasureShaftComb(const FaultFrequencies& ff, const EnvelopeEvidence& lines,
                                        ShaftOrderComb* comb) {
  const double fr = ff.shaft_hz;
  if (!(fr > 0.0) || spectrum_size_ == 0) return;
  const int H = options_.harmonics;
  const double top =
      H * std::max({ff.bpfi_hz, ff.bpfo_hz, 2.0 * ff.bsf_hz}) * (1.0 + options_.slip_tolerance);
  const double margin = options_.slip_tolerance + options_.shaft_tolerance;
  auto near_own_line = [&](double f) {
    for (int h = 1; h <= H; ++h) {
      for (double line : {h * ff.bpfo_hz, h * ff.bpfi_hz, h * 2.0 * ff.bsf_hz, h * ff.bpfi_hz - fr,
                          h * ff.bpfi_hz + fr}) {
        if (std::fabs(f - line) <= margin * line) return true;
      }
    }
    return false;
  };
  size_t integers = 0, halves = 0;
  for (int twice = 3; twice <= 2 * kMaxCombOrder && twice * fr / 2 <= top &&
                      (integers < kCombOrdersRead || halves < kCombOrdersRead);
       ++twice) {
    const double f = twice * fr / 2;
    size_t* count = twice % 2 == 0 ? &integers : &halves;
    if (*count == kCombOrdersRead || near_own_line(f)) continue;
    double delta = 0.0;
    const double s = LineStrength(f, 1, options_.shaft_tolerance, &delta);
    if (!(s > 0.0)) continue;  // outside the spectrum
    (twice % 2 == 0 ? integer_orders_ : half_orders_)[(*count)++] = s;
  }
  auto median = [](double* v, size_t count) {
    if (count == 0) return 0.0;
    std::sort(v, v + count);
    return count % 2 ? v[count / 2] : 0.5 * (v[count / 2 - 1] + v[count / 2]);
  };
  comb->integer_orders = median(integer_orders_.data(), integers);
  comb->half_orders = median(half_orders_.data(), halves);
  comb->bpfo = lines.bpfo;
  comb->bpfi = lines.bpfi;
  comb->bsf2 = lines.bsf2;
  const double threshold = options_.shaft_comb_min_ratio;
  if (!(threshold > 0.0)) return;
  // No bearing defect makes a half-order comb, and no outer-race or ball defect an integer
  // one; an inner-race defect modulated at f_r does, so BPFI is searched without the integer
  // orders only where its own frequency lies off them (file comment, step 4).
  double step = 0.0;
  if (comb->half_orders >= threshold) {
    step = fr / 2;
  } else if (comb->integer_orders >= threshold) {
    step = fr;
  } else {
    return;
  }
  comb->step_orders = step / fr;
  double delta = 0.0;
  comb->bpfo =
      std::min(lines.bpfo, LineStrength(ff.bpfo_hz, H, options_.slip_tolerance, &delta, step));
  comb->bsf2 =
      std::min(lines.bsf2, LineStrength(2.0 * ff.bsf_hz, H, options_.slip_tolerance, &delta, step));
  if (step < fr || !OnComb(ff.bpfi_hz, fr)) {
    comb->bpfi =
        std::min(lines.bpfi, LineStrength(ff.bpfi_hz, H, options_.slip_tolerance, &delta, step));
  } else {
    comb->bpfi_on_comb = true;
  }
}

bool EnvelopeAnalyzer::OnComb(double f_hz, double step_hz) const {
  const double order = std::round(f_hz / step_hz);
  if (order < 1.0) return false;
  const double at = order * step_hz;
  return std::fabs(f_hz - at) <= options_.shaft_tolerance * at + resolution_hz_;
}

double EnvelopeAnalyzer::ValueAt(double f_hz) const {
  const double pos = f_hz / resolution_hz_;
  if (pos < 1.0 || pos + 1.0 >= static_cast<double>(spectrum_size_)) return 0.0;
  const size_t k = static_cast<size_t>(pos);
  return std::max(env_spectrum_[k], env_spectrum_[k + 1]);
}

double EnvelopeAnalyzer::Background(double f_hz, double exclude_hz) {
  const double w = std::max(options_.background_min_hz, options_.background_fraction * f_hz);
  const double last = static_cast<double>(spectrum_size_) - 1.0;
  const long lo = std::max(1L, static_cast<long>(std::ceil((f_hz - w) / resolution_hz_)));
  const long hi = std::min(static_cast<long>(last), static_cast<long>((f_hz + w) / resolution_hz_));
  size_t count = 0;
  for (long k = lo; k <= hi; ++k) {
    const double f = static_cast<double>(k) * resolution_hz_;
    if (std::fabs(f - f_hz) <= exclude_hz) continue;
    scratch_[count++] = env_spectrum_[k];
  }
  if (count == 0) return 0.0;
  auto mid = scratch_.begin() + count / 2;
  std::nth_element(scratch_.begin(), mid, scratch_.begin() + count);
  return *mid;
}

double EnvelopeAnalyzer::PointStrength(double f_hz) {
  if (!(f_hz > 0.0) || spectrum_size_ == 0) return 0.0;
  const double v = ValueAt(f_hz);
  const double b = Background(f_hz, 1.5 * resolution_hz_);
  if (v <= 0.0) return 0.0;
  return b > 0.0 ? v / b : 0.0;
}

double EnvelopeAnalyzer::LineStrength(double f_hz, int harmonics, double tolerance, double* delta,
                                      double comb_step_hz) {
  *delta = 0.0;
  if (!(f_hz > 0.0) || spectrum_size_ == 0) return 0.0;
  const double nyquist_env = resolution_hz_ * (static_cast<double>(spectrum_size_) - 2.0);
  // Only harmonics whose search interval and background fit in the spectrum.
  int H = 0;
  for (int h = 1; h <= harmonics; ++h) {
    const double f = h * f_hz;
    const double w = std::max(options_.background_min_hz, options_.background_fraction * f);
    if (f * (1.0 + tolerance) + w < nyquist_env && f * (1.0 - tolerance) > resolution_hz_) H = h;
  }
  if (H == 0) return 0.0;
  double bg[16];
  for (int h = 1; h <= H; ++h) {
    bg[h] = Background(h * f_hz, h * f_hz * tolerance + resolution_hz_);
    if (!(bg[h] > 0.0)) return 0.0;
  }
  double weight[16];
  for (int h = 1; h <= H; ++h) weight[h] = 1.0 / h;
  const double step = 0.5 * resolution_hz_ / (H * f_hz);
  const int steps = static_cast<int>(std::ceil(tolerance / step));
  double best = 0.0;
  for (int s = -steps; s <= steps; ++s) {
    const double d = steps ? tolerance * s / steps : 0.0;
    double score = 0.0, kept = 0.0;  // kept: the weights of the harmonics read
    for (int h = 1; h <= H; ++h) {
      const double f = h * f_hz * (1.0 + d);
      if (comb_step_hz > 0.0 && OnComb(f, comb_step_hz)) continue;
      score += weight[h] * ValueAt(f) / bg[h];
      kept += weight[h];
    }
    score = kept > 0.0 ? score / kept : 0.0;
    if (score > best) {
      best = score;
      *delta = d;
    }
  }
  return best;
}

}  // namespace bdx
