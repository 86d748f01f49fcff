#include "engine/sim/background.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "engine/dsp/ar.h"
#include "engine/dsp/fft.h"
#include "engine/dsp/stats.h"

namespace bdx {

struct GaussianSource::Engine {
  explicit Engine(uint64_t seed) : rng(seed) {}
  std::mt19937_64 rng;
};

GaussianSource::GaussianSource(uint64_t seed) : engine_(new Engine(seed)) {}
GaussianSource::~GaussianSource() { delete engine_; }

double GaussianSource::Next() {
  std::mt19937_64& rng = engine_->rng;
  const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

bool BackgroundFitOptions::IsValid(std::string* error) const {
  if (min_order < 1) {
    if (error) *error = "min_order must be >= 1";
    return false;
  }
  if (max_order < min_order || max_order > 512) {
    if (error) *error = "max_order must be in [min_order, 512]";
    return false;
  }
  return true;
}

Status ArProcessGain(const std::vector<double>& ar, double* variance_per_unit_innovation) {
  // Step-down (inverse Levinson) recursion, in the sign convention of engine/dsp/ar.h:
  //   k_m = a_m^(m);  a_i^(m−1) = (a_i^(m) + k_m a_(m−i)^(m)) / (1 − k_m²).
  std::vector<double> a = ar, prev(ar.size());
  double gain = 1;
  for (size_t m = a.size(); m >= 1; --m) {
    const double k = a[m - 1];
    if (!std::isfinite(k) || std::fabs(k) >= 1) {
      return Status::InvalidArgument("AR background is not stable: reflection coefficient k_" +
                                     std::to_string(m) + " = " + std::to_string(k) +
                                     " (|k| must be < 1)");
    }
    const double d = 1 - k * k;
    gain /= d;
    for (size_t i = 1; i < m; ++i) prev[i - 1] = (a[i - 1] + k * a[m - i - 1]) / d;
    for (size_t i = 1; i < m; ++i) a[i - 1] = prev[i - 1];
  }
  *variance_per_unit_innovation = gain;
  return Status::Ok();
}

Status FitBackgroundAr(const std::vector<double>& x, const BackgroundFitOptions& options,
                       std::vector<double>* ar) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("background fit: " + error);
  if (x.size() < 16 * static_cast<size_t>(options.max_order)) {
    return Status::InvalidArgument("background fit: the record has " + std::to_string(x.size()) +
                                   " samples, fewer than 16 × max_order");
  }
  if (!(StandardDeviation(x.data(), x.size()) > 0)) {
    return Status::InvalidArgument("background fit: the record is constant");
  }
  ArModel model(x.size(), options.max_order);
  ArOptions o;
  o.min_order = options.min_order;
  o.max_order = options.max_order;
  o.criterion = ArCriterion::kAic;
  model.Fit(x.data(), x.size(), o);
  if (model.order() < 1) return Status::InvalidArgument("background fit: no AR order fits");
  ar->assign(model.coefficients(), model.coefficients() + model.order());
  double unused = 0;
  return ArProcessGain(*ar, &unused);
}

namespace {

// Two-sided Welch PSD of x on `n` bins (Hann, 50 % overlap, segment means removed), scaled so
// that Σ_k psd[k] / n is the variance.
void WelchPsd(const std::vector<double>& x, size_t n, std::vector<double>* psd) {
  const RealFft fft(n);
  AlignedVector<double> seg(n);
  AlignedVector<Complex> bins(fft.bins());
  std::vector<double> w(n);
  double w2 = 0;
  for (size_t i = 0; i < n; ++i) w[i] = 0.5 - 0.5 * std::cos(2 * M_PI * i / n), w2 += w[i] * w[i];
  psd->assign(n / 2 + 1, 0.0);
  int segments = 0;
  for (size_t start = 0; start + n <= x.size(); start += n / 2, ++segments) {
    const double mean = Mean(&x[start], n);
    for (size_t i = 0; i < n; ++i) seg[i] = (x[start + i] - mean) * w[i];
    fft.Forward(seg.data(), bins.data());
    for (size_t k = 0; k <= n / 2; ++k) (*psd)[k] += std::norm(bins[k]);
  }
  for (double& v : *psd) v /= segments * w2;
}

}  // namespace

Status FitResidualBackgroundAr(const std::vector<double>& record,
                               const std::vector<double>& model_part,
                               const BackgroundFitOptions& options, std::vector<double>* ar,
                               double* rms_g, int segment, double floor_fraction) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("background fit: " + error);
  const size_t n = static_cast<size_t>(segment);
  if (segment < 64 || (n & (n - 1)) != 0 || n < 2 * static_cast<size_t>(options.max_order))
    return Status::InvalidArgument(
        "background fit: segment must be a power of two >= 2 × max_order");
  if (!(floor_fraction > 0 && floor_fraction < 1))
    return Status::InvalidArgument("background fit: floor_fraction must be in (0, 1)");
  if (record.size() < std::max(n, 16 * static_cast<size_t>(options.max_order)) ||
      model_part.size() < n)
    return Status::InvalidArgument("background fit: records shorter than one segment");
  if (!(StandardDeviation(record.data(), record.size()) > 0))
    return Status::InvalidArgument("background fit: the record is constant");
  std::vector<double> pr, pm;
  WelchPsd(record, n, &pr);
  WelchPsd(model_part, n, &pm);
  // Autocorrelation r(m) = (1/n) Σ_k S_k e^{i2πkm/n} of the residual spectrum (real, even).
  const RealFft fft(n);
  AlignedVector<Complex> spectrum(fft.bins());
  AlignedVector<double> r(n);
  for (size_t k = 0; k <= n / 2; ++k)
    spectrum[k] = Complex(std::max(pr[k] - pm[k], floor_fraction * pr[k]) / n, 0.0);
  fft.Inverse(spectrum.data(), r.data());  // unnormalised inverse: Σ_k, as the forward
  const int max_order = options.max_order;
  std::vector<double> table(static_cast<size_t>(max_order + 1) * (max_order + 1)),
      sigma2(max_order + 1);
  const int reached = LevinsonDurbin(r.data(), max_order, table.data(), sigma2.data());
  if (reached < 1) return Status::InvalidArgument("background fit: no AR order fits");
  int best_p = std::min(options.min_order, reached);
  double best = std::numeric_limits<double>::infinity();
  for (int p = best_p; p <= reached; ++p) {
    const double aic = static_cast<double>(record.size()) * std::log(sigma2[p]) + 2.0 * p;
    if (aic < best) best = aic, best_p = p;
  }
  const double* a = &table[static_cast<size_t>(best_p) * (max_order + 1) + 1];
  ar->assign(a, a + best_p);
  *rms_g = std::sqrt(r[0]);
  double unused = 0;
  return ArProcessGain(*ar, &unused);
}

Status AddArBackground(const std::vector<double>& ar, double rms_g, uint64_t seed,
                       std::vector<double>* signal, int burn_in) {
  if (!(std::isfinite(rms_g) && rms_g >= 0)) {
    return Status::InvalidArgument("background rms_g must be finite and >= 0");
  }
  if (burn_in < 0) return Status::InvalidArgument("background burn_in must be >= 0");
  double variance = 1;
  BDX_RETURN_IF_ERROR(ArProcessGain(ar, &variance));
  if (rms_g == 0) return Status::Ok();
  GaussianSource gauss(seed);
  if (ar.empty()) {  // white: the same draws as the simulator's white noise always made
    for (double& y : *signal) y += rms_g * gauss.Next();
    return Status::Ok();
  }
  const double g = rms_g / std::sqrt(variance);
  const size_t p = ar.size();
  // history[(n − k) mod p] holds b(n − k); a circular buffer of the last p values.
  std::vector<double> history(p, 0.0);
  size_t head = 0;  // slot of b(n − 1)
  auto next = [&]() {
    double b = g * gauss.Next();
    size_t slot = head;
    for (size_t k = 0; k < p; ++k) {
      b += ar[k] * history[slot];
      slot = slot == 0 ? p - 1 : slot - 1;
    }
    head = head + 1 == p ? 0 : head + 1;
    history[head] = b;
    return b;
  };
  for (int i = 0; i < burn_in; ++i) next();
  for (double& y : *signal) y += next();
  return Status::Ok();
}

}  // namespace bdx
