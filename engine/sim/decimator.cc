#include "engine/sim/decimator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/dsp/kaiser.h"

namespace bdx {

bool DecimatorDesign::IsValid(std::string* error) const {
  auto fail = [error](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (factor < 1) return fail("factor must be >= 1");
  if (!(pass_fraction > 0 && pass_fraction < stop_fraction))
    return fail("pass_fraction must be in (0, stop_fraction)");
  if (!(stop_fraction <= 1.0)) return fail("stop_fraction must be <= 1");
  if (!(attenuation_db >= 20 && attenuation_db <= 200))
    return fail("attenuation_db must be in [20, 200]");
  return true;
}

Status DesignDecimationFilter(const DecimatorDesign& d, std::vector<double>* taps) {
  std::string err;
  if (!d.IsValid(&err)) return Status::InvalidArgument("decimator: " + err);
  if (d.factor == 1) {
    taps->assign(1, 1.0);
    return Status::Ok();
  }
  // Frequencies relative to the input rate.
  const double fp = d.pass_fraction / d.factor, fs = d.stop_fraction / d.factor;
  const double fc = 0.5 * (fp + fs);
  const double a = d.attenuation_db;
  // Kaiser's formulas for β and the length.
  const double beta = KaiserBeta(a);
  int n = static_cast<int>(std::ceil((a - 7.95) / (14.36 * (fs - fp)))) + 1;
  if (n % 2 == 0) ++n;
  taps->resize(n);
  const int mid = n / 2;
  const double i0b = BesselI0(beta);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const int k = i - mid;
    const double sinc = k == 0 ? 2 * fc : std::sin(2 * M_PI * fc * k) / (M_PI * k);
    const double r = static_cast<double>(k) / mid;
    // The end taps sit at |r| = 1 and keep the window's edge value I0(0) / I0(β) (KaiserWindow
    // is 0 there, as the resampler's continuous kernel needs).
    const double w = std::fabs(r) < 1 ? KaiserWindow(r, beta, i0b) : 1.0 / i0b;
    (*taps)[i] = sinc * w;
    sum += (*taps)[i];
  }
  for (double& t : *taps) t /= sum;
  return Status::Ok();
}

Status DecimateRecord(const std::vector<double>& in, const DecimatorDesign& design,
                      std::vector<double>* out) {
  std::vector<double> taps;
  BDX_RETURN_IF_ERROR(DesignDecimationFilter(design, &taps));
  const int64_t delay = static_cast<int64_t>(taps.size() - 1) / 2;
  const int64_t n = static_cast<int64_t>(in.size());
  const int64_t factor = design.factor;
  out->clear();
  out->reserve(static_cast<size_t>((n + factor - 1) / factor));
  for (int64_t centre = 0; centre < n; centre += factor) {
    double acc = 0;
    // Taps whose sample lies inside the record: centre + delay − t in [0, n).
    const int64_t t_lo = std::max<int64_t>(0, centre + delay - (n - 1));
    const int64_t t_hi = std::min<int64_t>(static_cast<int64_t>(taps.size()) - 1, centre + delay);
    for (int64_t t = t_lo; t <= t_hi; ++t)
      acc += taps[static_cast<size_t>(t)] * in[static_cast<size_t>(centre + delay - t)];
    out->push_back(acc);
  }
  return Status::Ok();
}

PolyphaseDecimator::PolyphaseDecimator(const std::vector<double>& fir, int f)
    : factor(f),
      taps(static_cast<int64_t>(fir.size())),
      in_flight((static_cast<int64_t>(fir.size()) + f - 1) / f),
      table(static_cast<size_t>(f * in_flight), 0.0) {
  for (int64_t j = 0; j < taps; ++j)
    table[static_cast<size_t>(j % factor * in_flight + j / factor)] = fir[static_cast<size_t>(j)];
}

DecimatorStream::DecimatorStream(const PolyphaseDecimator* d)
    : d_(d),
      done_phase_((d->taps - 1) % d->factor),
      done_slot_((d->taps - 1) / d->factor),
      sums_(static_cast<size_t>(d->in_flight), 0.0) {}

void DecimatorStream::Reset() {
  phase_ = 0;
  started_ = 0;
  std::fill(sums_.begin(), sums_.end(), 0.0);
}

}  // namespace bdx
