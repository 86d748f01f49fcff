#include "engine/sim/calibration.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>

#include "engine/dsp/band_power.h"
#include "engine/dsp/fft.h"
#include "engine/dsp/stats.h"
#include "engine/sim/bearing_model.h"
#include "engine/sim/two_stage_minimise.h"

namespace bdx {
namespace {

// Frequencies of BandSpectrum's lines.
std::vector<double> LineFrequencies(double fs, const CalibrationOptions& o) {
  const size_t n = static_cast<size_t>(o.segment);
  const size_t lo = static_cast<size_t>(std::ceil(o.min_hz * n / fs));
  const size_t hi = static_cast<size_t>(std::floor(o.max_hz * n / fs));
  std::vector<double> f;
  for (size_t k = lo; k <= hi; ++k) f.push_back(k * fs / n);
  return f;
}

double MeanDb(const std::vector<double>& lines, const std::vector<double>& f, double lo, double hi,
              double scale = 1) {
  double e = 0;
  int n = 0;
  for (size_t k = 0; k < f.size(); ++k)
    if (f[k] >= lo && f[k] < hi) e += scale * scale * lines[k] * lines[k], ++n;
  return n ? 10 * std::log10(e / n) : 0;
}

double BandJ(const std::vector<double>& a, const std::vector<double>& b,
             const std::vector<double>& f, double lo, double hi, double scale) {
  std::vector<double> x, y;
  for (size_t k = 0; k < f.size(); ++k)
    if (f[k] >= lo && f[k] < hi) x.push_back(scale * a[k]), y.push_back(b[k]);
  return JDivergence(x, y);
}

// p: the log parameters below, then (when the housing is fitted) its outer radius, mm.
SimulatorOptions Apply(const SimulatorOptions& start, const double* p, bool housing) {
  SimulatorOptions o = start;
  if (housing) o.housing_outer_radius_mm = p[5];
  o.rayleigh_alpha_1_s = std::exp(p[0]);
  o.rayleigh_beta_s = std::exp(p[1]);
  o.support_radial_stiffness_n_m = start.support_radial_stiffness_n_m * std::exp(p[2]);
  o.support_tangential_stiffness_n_m = start.support_tangential_stiffness_n_m * std::exp(p[2]);
  o.sensor_mount_hz = std::exp(p[3]);
  o.sensor_mount_damping_ratio = std::exp(p[4]);
  return o;
}

// A row's J against the recording's lines: the healthy model plus `noise_ar` background.
Status RowJ(const SimulationRequest& request, const SimulatorOptions& options, double noise_g,
            const std::vector<double>& noise_ar, const std::vector<double>& target,
            const CalibrationOptions& co, double* j, std::vector<double>* lines) {
  SimulationRequest r = request;
  r.duration_s = co.row_s;
  r.noise_g_rms = noise_g;
  r.noise_ar = noise_ar;
  r.seed = 1;
  std::vector<double> y;
  BDX_RETURN_IF_ERROR(SimulateAcceleration(r, options, &y));
  BDX_RETURN_IF_ERROR(BandSpectrum(y, r.sample_rate_hz, co, lines));
  *j = JDivergence(target, *lines);
  return Status::Ok();
}

// RMS of the model's own (noise-free) healthy record, and (optionally) the record.
Status ModelRms(const SimulationRequest& request, const SimulatorOptions& options,
                const CalibrationOptions& co, double* rms, std::vector<double>* record = nullptr) {
  SimulationRequest r = request;
  r.duration_s = co.record_s;
  r.noise_g_rms = 0;
  r.noise_ar.clear();
  std::vector<double> y;
  BDX_RETURN_IF_ERROR(SimulateAcceleration(r, options, &y));
  *rms = StandardDeviation(y.data(), y.size());
  if (record) *record = std::move(y);
  return Status::Ok();
}

}  // namespace

bool CalibrationOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(min_hz >= 0 && max_hz > min_hz)) return fail("max_hz must be > min_hz >= 0");
  if (segment < 64 || (segment & (segment - 1)) != 0)
    return fail("segment must be a power of two >= 64");
  if (!(floor_fraction > 0 && floor_fraction < 1)) return fail("floor_fraction must be in (0, 1)");
  if (!(tone_window_hz >= 0)) return fail("tone_window_hz must be >= 0");
  if (!(record_s > 0 && record_s <= 60)) return fail("record_s must be in (0, 60]");
  if (!(row_s >= 0 && row_s <= 60)) return fail("row_s must be in [0, 60]");
  if (global_evaluations < 0) return fail("global_evaluations must be >= 0");
  if (local_max_evaluations < 1) return fail("local_max_evaluations must be >= 1");
  if (!(local_xtol > 0)) return fail("local_xtol must be > 0");
  if (!(local_ftol > 0)) return fail("local_ftol must be > 0");
  if (!(factor > 1)) return fail("factor must be > 1");
  if (!(damping_factor > 1)) return fail("damping_factor must be > 1");
  if (!(own_excess_weight >= 0)) return fail("own_excess_weight must be >= 0");
  if (!(own_record_s > 0 && own_record_s <= 60)) return fail("own_record_s must be in (0, 60]");
  if (!(mount_min_hz > 0 && mount_max_hz > mount_min_hz))
    return fail("mount_max_hz must be > mount_min_hz > 0");
  if (!(mount_min_zeta > 0 && mount_max_zeta > mount_min_zeta && mount_max_zeta <= 1))
    return fail("mount_min_zeta, mount_max_zeta must satisfy 0 < min < max <= 1");
  if (housing_min_outer_radius_mm != 0 || housing_max_outer_radius_mm != 0) {
    if (!(housing_min_outer_radius_mm > 0 &&
          housing_max_outer_radius_mm > housing_min_outer_radius_mm &&
          housing_max_outer_radius_mm <= 1000))
      return fail(
          "housing_min_outer_radius_mm, housing_max_outer_radius_mm must satisfy 0 < min < max "
          "<= 1000 mm, or both be 0");
  }
  std::string e;
  if (!background.IsValid(&e)) return fail("background: invalid AR order range");
  return true;
}

double JDivergence(const std::vector<double>& q1, const std::vector<double>& q2) {
  const size_t m = std::min(q1.size(), q2.size());
  double sum = 0;
  for (size_t j = 0; j < m; ++j) sum += q1[j] / q2[j] + q2[j] / q1[j] - 2;
  return m ? sum / (2.0 * m) : 0;
}

double ScaledJDivergence(const std::vector<double>& q1, const std::vector<double>& q2,
                         double* scale) {
  const size_t m = std::min(q1.size(), q2.size());
  double a = 0, b = 0;  // Σ q1/q2, Σ q2/q1
  for (size_t j = 0; j < m; ++j) a += q1[j] / q2[j], b += q2[j] / q1[j];
  const double c = m ? std::sqrt(b / a) : 1;
  if (scale) *scale = c;
  // J(c q1, q2) = (c a + b / c − 2m) / 2m = (2 √(a b) − 2m) / 2m.
  return m ? (c * a + b / c - 2.0 * m) / (2.0 * m) : 0;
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
  std::vector<double> psd;
  BDX_RETURN_IF_ERROR(WelchPower(x.data(), x.size(), n, lo, hi, &psd));
  lines->resize(psd.size());
  double top = 0;
  for (size_t k = 0; k < psd.size(); ++k) {
    (*lines)[k] = std::sqrt(psd[k]);
    top = std::max(top, (*lines)[k]);
  }
  const double floor = std::max(top * o.floor_fraction, 1e-300);
  for (double& v : *lines) v = std::max(v, floor);
  return Status::Ok();
}

std::vector<double> ContinuousSpectrum(const std::vector<double>& lines, double fs,
                                       const CalibrationOptions& o) {
  const double line_hz = fs / o.segment;
  const auto half =
      static_cast<size_t>(std::max(0.0, std::floor(0.5 * o.tone_window_hz / line_hz)));
  return half == 0 ? lines : RunningMedian(lines, half);
}

Status TransferPathSpectrum(const SimulationRequest& request, const SimulatorOptions& options,
                            const CalibrationOptions& co, std::vector<double>* lines) {
  std::string err;
  if (!co.IsValid(&err)) return Status::InvalidArgument("calibration options: " + err);
  SimulationRequest r = request;
  r.defects.clear();
  r.noise_g_rms = 0;
  r.noise_ar.clear();
  BearingModel model;
  BDX_RETURN_IF_ERROR(BearingModel::Create(r, options, &model));
  const std::vector<double> f = LineFrequencies(r.sample_rate_hz, co);
  std::vector<std::complex<double>> h;
  model.ContactToSensorResponse(0, f, &h);
  const std::vector<double>& taps = model.antialias_taps();
  const double dt = model.step_s();
  lines->resize(f.size());
  double top = 0;
  for (size_t k = 0; k < f.size(); ++k) {
    // Anti-alias FIR response at f (its linear phase does not matter for a magnitude).
    const std::complex<double> step = std::polar(1.0, -2 * M_PI * f[k] * dt);
    std::complex<double> z = 1, aa = 0;
    for (double t : taps) aa += t * z, z *= step;
    (*lines)[k] = std::abs(h[k]) * std::abs(aa);
    top = std::max(top, (*lines)[k]);
  }
  const double floor = std::max(top * co.floor_fraction, 1e-300);
  for (double& v : *lines) v = std::max(v, floor);
  return Status::Ok();
}

Status FitTransferPath(const SimulationRequest& request, const std::vector<double>& target,
                       const SimulatorOptions& start, const CalibrationOptions& co,
                       CalibrationResult* out) {
  std::string err;
  if (!co.IsValid(&err)) return Status::InvalidArgument("calibration options: " + err);
  if (!request.defects.empty())
    return Status::InvalidArgument("calibration request must describe a healthy bearing");
  Status failure;
  int evaluations = 0;
  // Mean excess (nepers) of the options' own healthy spectrum over the target.
  auto own_excess = [&](const SimulatorOptions& o, double* excess) -> Status {
    *excess = 0;
    if (co.own_excess_weight <= 0) return Status::Ok();
    SimulationRequest r = request;
    r.duration_s = co.own_record_s;
    r.noise_g_rms = 0;
    r.noise_ar.clear();
    std::vector<double> y, lines;
    BDX_RETURN_IF_ERROR(SimulateAcceleration(r, o, &y));
    BDX_RETURN_IF_ERROR(BandSpectrum(y, r.sample_rate_hz, co, &lines));
    if (lines.size() != target.size()) return Status::Internal("line count mismatch");
    for (size_t k = 0; k < lines.size(); ++k)
      *excess += std::max(0.0, std::log(lines[k] / target[k])) / lines.size();
    return Status::Ok();
  };
  auto cost = [&](const double* p) {
    ++evaluations;
    std::vector<double> lines;
    const SimulatorOptions o = Apply(start, p, co.fits_housing());
    Status s = TransferPathSpectrum(request, o, co, &lines);
    double excess = 0;
    if (s.ok() && lines.size() != target.size()) s = Status::Internal("line count mismatch");
    if (s.ok()) s = own_excess(o, &excess);
    if (!s.ok()) {
      if (failure.ok()) failure = s;
      return 1e300;
    }
    return ScaledJDivergence(lines, target) + co.own_excess_weight * excess;
  };
  std::vector<double> start_lines;
  BDX_RETURN_IF_ERROR(TransferPathSpectrum(request, start, co, &start_lines));
  if (start_lines.size() != target.size())
    return Status::InvalidArgument("target has " + std::to_string(target.size()) +
                                   " lines, the band " + std::to_string(start_lines.size()));
  out->j_divergence_start = ScaledJDivergence(start_lines, target);
  BDX_RETURN_IF_ERROR(own_excess(start, &out->own_excess_start));

  const double lf = std::log(co.factor), ld = std::log(co.damping_factor);
  const double a0 = std::log(std::max(start.rayleigh_alpha_1_s, 1e-3));
  const double b0 = std::log(std::max(start.rayleigh_beta_s, 1e-12));
  std::vector<double> lower = {a0 - ld, b0 - ld, -lf, std::log(co.mount_min_hz),
                               std::log(co.mount_min_zeta)};
  std::vector<double> upper = {a0 + ld, b0 + ld, lf, std::log(co.mount_max_hz),
                               std::log(co.mount_max_zeta)};
  std::vector<double> x = {a0, b0, 0, std::log(0.5 * (co.mount_min_hz + co.mount_max_hz)),
                           std::log(0.05)};
  if (co.fits_housing()) {
    lower.push_back(co.housing_min_outer_radius_mm);
    upper.push_back(co.housing_max_outer_radius_mm);
    x.push_back(std::clamp(start.housing_outer_radius_mm, co.housing_min_outer_radius_mm,
                           co.housing_max_outer_radius_mm));
  }
  const double f0 = cost(x.data());
  TwoStageOptions two;
  two.global_evaluations = co.global_evaluations;
  two.local_max_evaluations = co.local_max_evaluations;
  two.local_xtol_abs = co.local_xtol;
  two.local_ftol_rel = co.local_ftol;
  TwoStageResult fit;
  const Status minimised = TwoStageMinimise(cost, lower, upper, x, f0, &evaluations, two, &fit);
  if (!failure.ok()) return failure;
  BDX_RETURN_IF_ERROR(minimised);
  x = fit.x;
  out->global_evaluations = fit.global_evaluations;
  out->local_evaluations = fit.local_evaluations;
  out->local_converged = fit.local_converged;
  out->options = Apply(start, x.data(), co.fits_housing());
  std::vector<double> fitted;
  BDX_RETURN_IF_ERROR(TransferPathSpectrum(request, out->options, co, &fitted));
  out->j_divergence = ScaledJDivergence(fitted, target);
  BDX_RETURN_IF_ERROR(own_excess(out->options, &out->own_excess));
  out->evaluations = evaluations;
  // The search starts mid-box, not at `start` (whose mount may lie outside the box, e.g.
  // rigid): on a small budget its best can be worse than `start` itself. Never return that.
  if (out->j_divergence + co.own_excess_weight * out->own_excess >
      out->j_divergence_start + co.own_excess_weight * out->own_excess_start) {
    out->options = start;
    out->j_divergence = out->j_divergence_start;
    out->own_excess = out->own_excess_start;
    out->kept_start = true;
  }
  return Status::Ok();
}

Status CalibrateToHealthyRecording(const SimulationRequest& request,
                                   const std::vector<double>& measured_g,
                                   const SimulatorOptions& start, const CalibrationOptions& co,
                                   CalibrationResult* out) {
  if (!request.defects.empty())
    return Status::InvalidArgument("calibration request must describe a healthy bearing");
  const double fs = request.sample_rate_hz;
  std::vector<double> measured_lines;
  BDX_RETURN_IF_ERROR(BandSpectrum(measured_g, fs, co, &measured_lines));
  const std::vector<double> target = ContinuousSpectrum(measured_lines, fs, co);
  BDX_RETURN_IF_ERROR(FitTransferPath(request, target, start, co, out));

  // The background: what the recording has beyond the fitted model's own healthy vibration,
  // band by band (FitResidualBackgroundAr).
  double start_rms = 0;
  std::vector<double> model_part;
  BDX_RETURN_IF_ERROR(ModelRms(request, start, co, &start_rms));
  BDX_RETURN_IF_ERROR(ModelRms(request, out->options, co, &out->simulated_rms_g, &model_part));
  out->measured_rms_g = StandardDeviation(measured_g.data(), measured_g.size());
  auto gap = [&](double model_rms) {  // the white background's level: the RMS gap
    return std::sqrt(
        std::max(0.0, out->measured_rms_g * out->measured_rms_g - model_rms * model_rms));
  };
  BDX_RETURN_IF_ERROR(FitResidualBackgroundAr(measured_g, model_part, co.background,
                                              &out->background_ar, &out->noise_g_rms,
                                              co.background_segment));

  // Per band: the path's shape before and after, and the calibrated row.
  const std::vector<double> f = LineFrequencies(fs, co);
  std::vector<double> path0, path1, row;
  BDX_RETURN_IF_ERROR(TransferPathSpectrum(request, start, co, &path0));
  BDX_RETURN_IF_ERROR(TransferPathSpectrum(request, out->options, co, &path1));
  double c0 = 1, c1 = 1;
  ScaledJDivergence(path0, target, &c0);
  ScaledJDivergence(path1, target, &c1);
  if (co.row_s > 0) {
    std::vector<double> unused;
    BDX_RETURN_IF_ERROR(RowJ(request, start, gap(start_rms), {}, measured_lines, co,
                             &out->j_row_start_white, &unused));
    BDX_RETURN_IF_ERROR(RowJ(request, out->options, out->noise_g_rms, {}, measured_lines, co,
                             &out->j_row_white, &unused));
    BDX_RETURN_IF_ERROR(RowJ(request, out->options, out->noise_g_rms, out->background_ar,
                             measured_lines, co, &out->j_row, &row));
  }
  out->bands.clear();
  // The structural bands (band_power.h), the last one closed at the compared band's top.
  for (int b = 0; b < kStructuralBandCount; ++b) {
    BandFit bf;
    const bool last = b + 1 == kStructuralBandCount;
    bf.lo_hz = std::max(kStructuralBandEdgesHz[b], co.min_hz);
    bf.hi_hz = std::min(last ? co.max_hz + 1e-9 : kStructuralBandEdgesHz[b + 1], co.max_hz + 1e-9);
    if (bf.hi_hz <= bf.lo_hz) continue;
    bf.measured_db = MeanDb(measured_lines, f, bf.lo_hz, bf.hi_hz);
    bf.continuous_db = MeanDb(target, f, bf.lo_hz, bf.hi_hz);
    bf.path_start_db = MeanDb(path0, f, bf.lo_hz, bf.hi_hz, c0);
    bf.path_db = MeanDb(path1, f, bf.lo_hz, bf.hi_hz, c1);
    bf.row_db = row.empty() ? 0 : MeanDb(row, f, bf.lo_hz, bf.hi_hz);
    bf.j_path_start = BandJ(path0, target, f, bf.lo_hz, bf.hi_hz, c0);
    bf.j_path = BandJ(path1, target, f, bf.lo_hz, bf.hi_hz, c1);
    out->bands.push_back(bf);
  }
  return Status::Ok();
}

}  // namespace bdx
