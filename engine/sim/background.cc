#include "engine/sim/background.h"

#include <cmath>
#include <random>

#include "engine/dsp/ar.h"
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
