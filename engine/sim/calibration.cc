#include "engine/sim/calibration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlopt.hpp>
#include <string>

#include "engine/dsp/fft.h"
#include "engine/dsp/stats.h"

namespace bdx {

bool CalibrationOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(min_hz >= 0 && max_hz > min_hz)) return fail("max_hz must be > min_hz >= 0");
  if (segment < 64 || (segment & (segment - 1)) != 0)
    return fail("segment must be a power of two >= 64");
  if (!(floor_fraction > 0 && floor_fraction < 1)) return fail("floor_fraction must be in (0, 1)");
  if (!(record_s > 0 && record_s <= 60)) return fail("record_s must be in (0, 60]");
  if (max_evaluations < 4) return fail("max_evaluations must be >= 4");
  return true;
}

double JDivergence(const std::vector<double>& q1, const std::vector<double>& q2) {
  const size_t m = std::min(q1.size(), q2.size());
  double sum = 0;
  for (size_t j = 0; j < m; ++j) sum += q1[j] / q2[j] + q2[j] / q1[j] - 2;
  return m ? sum / (2.0 * m) : 0;
}

Status BandSpectrum(const std::vector<double>& x, double fs, const CalibrationOptions& o,
                    std::vector<double>* lines) {
  std::string err;
  if (!o.IsValid(&err)) return Status::InvalidArgument("calibration options: " + err);
  const size_t n = static_cast<size_t>(o.segment);
  if (x.size() < n) return Status::InvalidArgument("signal shorter than one Welch segment");
  if (!(o.max_hz <= fs / 2)) return Status::InvalidArgument("max_hz must be <= fs / 2");
  const size_t lo = static_cast<size_t>(std::ceil(o.min_hz * n / fs));
  const size_t hi = static_cast<size_t>(std::floor(o.max_hz * n / fs));
  std::vector<double> psd(hi - lo + 1, 0.0);
  const RealFft fft(n);
  AlignedVector<double> segment(n);
  AlignedVector<Complex> bins(fft.bins());
  int segments = 0;
  for (size_t start = 0; start + n <= x.size(); start += n / 2, ++segments) {
    double mean = 0;
    for (size_t i = 0; i < n; ++i) mean += x[start + i] / n;
    for (size_t i = 0; i < n; ++i)
      segment[i] = (x[start + i] - mean) * (0.5 - 0.5 * std::cos(2 * M_PI * i / n));
    fft.Forward(segment.data(), bins.data());
    for (size_t k = lo; k <= hi; ++k) psd[k - lo] += std::norm(bins[k]);
  }
  lines->resize(psd.size());
  double top = 0;
  for (size_t k = 0; k < psd.size(); ++k) {
    (*lines)[k] = std::sqrt(psd[k] / segments);
    top = std::max(top, (*lines)[k]);
  }
  const double floor = std::max(top * o.floor_fraction, 1e-300);
  for (double& v : *lines) v = std::max(v, floor);
  return Status::Ok();
}

Status CalibrateToHealthyRecording(const SimulationRequest& request,
                                   const std::vector<double>& measured_g,
                                   const SimulatorOptions& start, const CalibrationOptions& options,
                                   CalibrationResult* out) {
  if (!request.defects.empty())
    return Status::InvalidArgument("calibration request must describe a healthy bearing");
  std::vector<double> target;
  BDX_RETURN_IF_ERROR(BandSpectrum(measured_g, request.sample_rate_hz, options, &target));
  SimulationRequest sim = request;
  sim.duration_s = options.record_s;
  sim.noise_g_rms = 0;
  // Parameters in log space: α_R, β_R, support-stiffness scale.
  auto apply = [&start](const std::array<double, 3>& p) {
    SimulatorOptions o = start;
    o.rayleigh_alpha_1_s = std::exp(p[0]);
    o.rayleigh_beta_s = std::exp(p[1]);
    o.support_radial_stiffness_n_m = start.support_radial_stiffness_n_m * std::exp(p[2]);
    o.support_tangential_stiffness_n_m = start.support_tangential_stiffness_n_m * std::exp(p[2]);
    return o;
  };
  int evaluations = 0;
  Status failure;
  auto cost = [&](const std::array<double, 3>& p) {
    ++evaluations;
    std::vector<double> y, lines;
    Status s = SimulateAcceleration(sim, apply(p), &y);
    if (s.ok()) s = BandSpectrum(y, sim.sample_rate_hz, options, &lines);
    if (!s.ok()) {
      failure = s;
      return 1e300;
    }
    return JDivergence(target, lines);
  };
  // NLopt's Nelder–Mead in log space from the start, initial steps of a factor e^0.7 ≈ 2,
  // bounded to a factor 100 either side of the start (a damping or a stiffness off by more is
  // a model error, not a calibration).
  const std::vector<double> x0 = {std::log(std::max(start.rayleigh_alpha_1_s, 1e-3)),
                                  std::log(std::max(start.rayleigh_beta_s, 1e-12)), 0.0};
  std::vector<double> x = x0;
  nlopt::opt opt(nlopt::LN_NELDERMEAD, 3);
  std::vector<double> lower(3), upper(3);
  for (int d = 0; d < 3; ++d) {
    lower[d] = x0[d] - std::log(100.0);
    upper[d] = x0[d] + std::log(100.0);
  }
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_initial_step(0.7);
  opt.set_maxeval(options.max_evaluations);
  opt.set_ftol_rel(1e-6);
  // NLopt takes a C callback: it reaches the lambda through this.
  using Cost = decltype(cost);
  struct Objective {
    Cost* evaluate;
    double first = -1;  // J at the start point (NLopt evaluates it first)
  } objective{&cost};
  opt.set_min_objective(static_cast<nlopt::vfunc>([](const std::vector<double>& p,
                                                     std::vector<double>& /*grad*/, void* data) {
                          auto* o = static_cast<Objective*>(data);
                          const double j = (*o->evaluate)({p[0], p[1], p[2]});
                          if (o->first < 0) o->first = j;
                          return j;
                        }),
                        &objective);
  double best = 0;
  try {
    opt.optimize(x, best);
  } catch (const std::exception& e) {
    if (failure.ok()) return Status::Internal(std::string("NLopt: ") + e.what());
  }
  if (!failure.ok()) return failure;
  out->j_divergence_start = objective.first;
  out->options = apply({x[0], x[1], x[2]});
  out->j_divergence = best;
  out->evaluations = evaluations;

  // The model carries no sensor or background noise; what the measured RMS has beyond the
  // fitted model's is taken as additive noise, in quadrature (healthy data only).
  std::vector<double> fitted;
  BDX_RETURN_IF_ERROR(SimulateAcceleration(sim, out->options, &fitted));
  out->measured_rms_g = StandardDeviation(measured_g.data(), measured_g.size());
  out->simulated_rms_g = StandardDeviation(fitted.data(), fitted.size());
  out->noise_g_rms = std::sqrt(std::max(0.0, out->measured_rms_g * out->measured_rms_g -
                                                 out->simulated_rms_g * out->simulated_rms_g));
  return Status::Ok();
}

}  // namespace bdx
