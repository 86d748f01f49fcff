#include "engine/dsp/resampler.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "engine/dsp/kaiser.h"
#include "engine/dsp/lag_products.h"

namespace bdx {
namespace {

double Sinc(double x) {
  if (std::fabs(x) < 1e-12) return 1.0;
  const double px = M_PI * x;
  return std::sin(px) / px;
}

}  // namespace

bool ResamplerOptions::IsValid(std::string* error) const {
  if (!(passband_fraction > 0.1 && passband_fraction < 0.99)) {
    *error = "passband_fraction must be in (0.1, 0.99)";
    return false;
  }
  if (!(stopband_attenuation_db >= 40.0 && stopband_attenuation_db <= 160.0)) {
    *error = "stopband_attenuation_db must be in [40, 160]";
    return false;
  }
  if (table_resolution < 16 || table_resolution > 65536) {
    *error = "table_resolution must be in [16, 65536]";
    return false;
  }
  return true;
}

Resampler::Resampler(const ResamplerOptions& options) : options_(options) {
  const double a = options_.stopband_attenuation_db;
  const double p = options_.passband_fraction;
  const double beta = KaiserBeta(a);
  const double delta = (1.0 - p) / 2.0;  // transition width, cycles per T
  half_length_ = static_cast<int>(std::ceil((a - 7.95) / (2.285 * 2.0 * M_PI * delta) / 2.0));
  const double fc = (p + 1.0) / 4.0;  // cutoff, cycles per T (Nyquist = 0.5)
  const int res = options_.table_resolution;
  table_.resize(static_cast<size_t>(half_length_) * res + 2);
  const double i0_beta = BesselI0(beta);
  for (size_t i = 0; i < table_.size(); ++i) {
    const double tau = static_cast<double>(i) / res;
    const double u = tau / half_length_;
    const double w = KaiserWindow(u, beta, i0_beta);
    table_[i] = 2.0 * fc * Sinc(2.0 * fc * tau) * w;
  }
}

size_t Resampler::OutputLength(size_t n, double in_rate_hz, double out_rate_hz) {
  if (n == 0) return 0;
  // The small epsilon keeps exact ratios (48 k → 12 k) from losing the last sample to
  // rounding.
  return static_cast<size_t>(
             std::floor(static_cast<double>(n - 1) * out_rate_hz / in_rate_hz + 1e-9)) +
         1;
}

template <typename T>
void Resampler::ResampleImpl(const T* in, size_t n, double in_rate_hz, double out_rate_hz,
                             double* out) const {
  const size_t n_out = OutputLength(n, in_rate_hz, out_rate_hz);
  if (in_rate_hz == out_rate_hz) {
    for (size_t i = 0; i < n; ++i) out[i] = static_cast<double>(in[i]);
    return;
  }
  const double r = in_rate_hz / out_rate_hz;  // input samples per output sample
  const double s = std::max(r, 1.0);          // kernel stretch, input samples per T
  const double inv_s = 1.0 / s;
  const double reach = half_length_ * s;  // kernel half-width, input samples
  const double res = options_.table_resolution;
  const long last = static_cast<long>(n) - 1;
  for (size_t m = 0; m < n_out; ++m) {
    const double centre = static_cast<double>(m) * r;
    const long k0 = std::max(0L, static_cast<long>(std::ceil(centre - reach)));
    const long k1 = std::min(last, static_cast<long>(std::floor(centre + reach)));
    double acc = 0.0;
    for (long k = k0; k <= k1; ++k) {
      // Inline table lookup: the hot loop of 48 k → 12 k.
      const double pos = std::fabs(centre - static_cast<double>(k)) * inv_s * res;
      const size_t i = static_cast<size_t>(pos);
      if (i + 1 >= table_.size()) continue;
      const double frac = pos - static_cast<double>(i);
      const double h = table_[i] + frac * (table_[i + 1] - table_[i]);
      acc += h * static_cast<double>(in[k]);
    }
    out[m] = acc * inv_s;
  }
}

double Resampler::KernelAt(double tau_abs) const {
  const double pos = tau_abs * options_.table_resolution;
  const size_t i = static_cast<size_t>(pos);
  if (i + 1 >= table_.size()) return 0.0;
  const double frac = pos - static_cast<double>(i);
  return table_[i] + frac * (table_[i + 1] - table_[i]);
}

bool Resampler::BuildPhases(double in_rate_hz, double out_rate_hz, ResampleWorkspace* ws) const {
  if (ws->phases_ > 0 && ws->in_rate_hz_ == in_rate_hz && ws->out_rate_hz_ == out_rate_hz)
    return true;
  ws->phases_ = 0;
  ws->in_rate_hz_ = in_rate_hz;
  ws->out_rate_hz_ = out_rate_hz;
  const double r = in_rate_hz / out_rate_hz;
  int q = 0;
  for (int c = 1; c <= 1024; ++c) {
    const double p = c * r;
    if (std::fabs(p - std::round(p)) < 1e-9 * p) {
      q = c;
      break;
    }
  }
  if (q == 0) return false;
  const long P = std::lround(q * r);
  const double s = std::max(r, 1.0);
  const int J = static_cast<int>(std::ceil(half_length_ * s)) + 1;
  const size_t per_phase = 2 * static_cast<size_t>(J) + 1;
  if (per_phase * q > ws->taps_.size() || static_cast<size_t>(q) > ws->base_.capacity())
    return false;
  ws->base_.resize(q);  // within capacity: no allocation
  for (int phi = 0; phi < q; ++phi) {
    const long num = static_cast<long>(phi) * P;
    ws->base_[phi] = num / q;
    const double frac = static_cast<double>(num % q) / q;  // centre − base, in [0, 1)
    double* taps = ws->taps_.data() + phi * per_phase;
    for (int j = -J; j <= J; ++j) taps[j + J] = KernelAt(std::fabs(frac - j) / s) / s;
  }
  ws->period_in_ = P;
  ws->half_taps_ = J;
  ws->phases_ = q;
  return true;
}

template <typename T>
void Resampler::ResamplePolyphase(const T* in, size_t n, double in_rate_hz, double out_rate_hz,
                                  double* out, ResampleWorkspace* ws) const {
  if (in_rate_hz == out_rate_hz || !BuildPhases(in_rate_hz, out_rate_hz, ws)) {
    ResampleImpl(in, n, in_rate_hz, out_rate_hz, out);
    return;
  }
  const size_t n_out = OutputLength(n, in_rate_hz, out_rate_hz);
  const int q = ws->phases_;
  const long J = ws->half_taps_;
  const size_t per_phase = 2 * static_cast<size_t>(J) + 1;
  const long last = static_cast<long>(n) - 1;
  for (size_t m = 0; m < n_out; ++m) {
    const long a = static_cast<long>(m / q);
    const int phi = static_cast<int>(m % q);
    const long c0 = a * ws->period_in_ + ws->base_[phi];
    const double* taps = ws->taps_.data() + phi * per_phase;
    const long k0 = c0 - J;
    double acc = 0.0;
    if (k0 >= 0 && c0 + J <= last) {
      if constexpr (std::is_same_v<T, double>) {
        acc = Dot(taps, in + k0, per_phase);
      } else {
        for (size_t j = 0; j < per_phase; ++j) acc += taps[j] * static_cast<double>(in[k0 + j]);
      }
    } else {
      for (long k = std::max(0L, k0); k <= std::min(last, c0 + J); ++k)
        acc += taps[k - k0] * static_cast<double>(in[k]);
    }
    out[m] = acc;
  }
}

void Resampler::Resample(const double* in, size_t n, double in_rate_hz, double out_rate_hz,
                         double* out, ResampleWorkspace* ws) const {
  ResamplePolyphase(in, n, in_rate_hz, out_rate_hz, out, ws);
}

void Resampler::Resample(const float* in, size_t n, double in_rate_hz, double out_rate_hz,
                         double* out, ResampleWorkspace* ws) const {
  ResamplePolyphase(in, n, in_rate_hz, out_rate_hz, out, ws);
}

void Resampler::Resample(const double* in, size_t n, double in_rate_hz, double out_rate_hz,
                         double* out) const {
  ResampleImpl(in, n, in_rate_hz, out_rate_hz, out);
}

void Resampler::Resample(const float* in, size_t n, double in_rate_hz, double out_rate_hz,
                         double* out) const {
  ResampleImpl(in, n, in_rate_hz, out_rate_hz, out);
}

}  // namespace bdx
