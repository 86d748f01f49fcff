#include "engine/dsp/features.h"

#include <cmath>
#include <string>
#include <vector>

#include "engine/dsp/ar.h"
#include "engine/dsp/envelope.h"
#include "engine/dsp/eva.h"
#include "engine/dsp/indices.h"
#include "engine/dsp/resampler.h"
#include "engine/dsp/stats.h"
#include "engine/dsp/wideband.h"

namespace bdx {
namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

}  // namespace

ArOptions MakeArOptions(const FeatureOptions& o) {
  ArOptions a;
  a.min_order = o.ar_min_order;
  a.max_order = o.ar_max_order;
  a.criterion = o.ar_criterion == FeatureOptions::ArCriterion::kAic
                    ? ArCriterion::kAic
                    : ArCriterion::kResidualKurtosis;
  a.coarse_step = o.ar_coarse_step;
  a.kurtosis_tolerance_se = o.ar_kurtosis_tolerance_se;
  return a;
}

EvaOptions MakeEvaOptions(const FeatureOptions& o) {
  EvaOptions e;
  e.min_length = o.eva_min_length;
  e.max_length = o.eva_max_length;
  e.max_iterations = o.eva_max_iterations;
  e.tolerance = o.eva_tolerance;
  e.min_kurtosis_gain = o.eva_min_kurtosis_gain;
  e.kurtosis_tolerance = o.eva_kurtosis_tolerance;
  return e;
}

EnvelopeOptions MakeEnvelopeOptions(const FeatureOptions& o) {
  EnvelopeOptions e;
  e.select_band = o.envelope_band_select;
  e.slip_tolerance = o.envelope_slip_tolerance;
  return e;
}

WidebandOptions MakeWidebandOptions(const FeatureOptions& o) {
  WidebandOptions w;
  w.max_rate_hz = o.wideband_max_rate_hz;
  w.min_rate_ratio = o.wideband_min_rate_ratio;
  w.max_duration_s = o.wideband_max_duration_s;
  w.ar = MakeArOptions(o);
  w.envelope = MakeEnvelopeOptions(o);
  return w;
}

bool FeatureOptions::IsValid(std::string* error) const {
  if (!(analysis_rate_hz >= 1000.0 && analysis_rate_hz <= 200000.0)) {
    *error = "analysis_rate_hz must be in [1000, 200000] Hz";
    return false;
  }
  if (!(min_duration_s > 0.0) || !std::isfinite(min_duration_s)) {
    *error = "min_duration_s must be > 0";
    return false;
  }
  const double min_samples = min_duration_s * analysis_rate_hz;
  if (min_samples < 8.0 * ar_max_order || min_samples < 8.0 * eva_max_length ||
      min_samples < spectrum_segment) {
    *error =
        "min_duration_s · analysis_rate_hz must be >= 8·ar_max_order, 8·eva_max_length "
        "and spectrum_segment";
    return false;
  }
  if (static_cast<double>(max_samples) < min_samples || max_samples > 50'000'000) {
    *error = "max_samples must be in [min_duration_s · analysis_rate_hz, 50000000]";
    return false;
  }
  if (spectrum_segment < 64 || (spectrum_segment & (spectrum_segment - 1)) != 0) {
    *error = "spectrum_segment must be a power of two >= 64";
    return false;
  }
  if (!(min_shaft_speed_rpm > 0.0 && max_shaft_speed_rpm > min_shaft_speed_rpm)) {
    *error = "shaft speed range must satisfy 0 < min_shaft_speed_rpm < max_shaft_speed_rpm";
    return false;
  }
  if (!(min_sample_rate_hz > 0.0 && max_sample_rate_hz > min_sample_rate_hz)) {
    *error = "sample rate range must satisfy 0 < min_sample_rate_hz < max_sample_rate_hz";
    return false;
  }
  std::string sub;
  if (!MakeArOptions(*this).IsValid(&sub) || !MakeEvaOptions(*this).IsValid(&sub) ||
      !MakeEnvelopeOptions(*this).IsValid(&sub) || !MakeWidebandOptions(*this).IsValid(&sub)) {
    *error = sub;
    return false;
  }
  return true;
}

struct FeatureExtractor::Impl {
  explicit Impl(const FeatureOptions& o)
      : options(o),
        ar(o.max_samples, o.ar_max_order),
        eva(o.max_samples, o.eva_max_length),
        index(o.spectrum_segment),
        envelope(o.max_samples, MakeEnvelopeOptions(o)),
        wideband(MakeWidebandOptions(o), o.analysis_rate_hz),
        ar_options(MakeArOptions(o)),
        eva_options(MakeEvaOptions(o)),
        resampled(o.max_samples, 0.0),
        residual(o.max_samples, 0.0),
        enhanced(o.max_samples, 0.0) {
    eva.Prepare(eva_options);
  }

  // `fixed_ar`: a_1…a_p to prewhiten with instead of fitting the window; null: fit it.
  template <typename T>
  Status Extract(const T* samples, size_t n, double fs, double rpm, const BearingGeometry& bearing,
                 const std::vector<double>* fixed_ar, Features* out);
  // The checks of Extract on the window alone; *na: its length at the analysis rate.
  template <typename T>
  Status CheckWindow(const T* samples, size_t n, double fs, double rpm, size_t* na) const;

  FeatureOptions options;
  Resampler resampler;
  ResampleWorkspace resample_ws;
  ArModel ar;
  EvaDeconvolver eva;
  IndexCalculator index;
  EnvelopeAnalyzer envelope;
  WidebandAnalyzer wideband;
  ArOptions ar_options;
  EvaOptions eva_options;
  std::vector<double> resampled, residual, enhanced;
  size_t resampled_size = 0, residual_size = 0, enhanced_size = 0;
  bool wideband_analysed = false;  // the last Extract's window had wideband lines
};

template <typename T>
Status FeatureExtractor::Impl::CheckWindow(const T* samples, size_t n, double fs, double rpm,
                                           size_t* na_out) const {
  if (n == 0) return Status::InvalidArgument("samples is empty");
  if (samples == nullptr) return Status::InvalidArgument("samples is null");
  if (!std::isfinite(fs) || fs < options.min_sample_rate_hz || fs > options.max_sample_rate_hz)
    return Status::InvalidArgument("sample_rate_hz must be in [" + Num(options.min_sample_rate_hz) +
                                   ", " + Num(options.max_sample_rate_hz) + "] Hz, got " + Num(fs));
  if (!std::isfinite(rpm) || rpm < options.min_shaft_speed_rpm || rpm > options.max_shaft_speed_rpm)
    return Status::InvalidArgument("shaft_speed_rpm must be in [" +
                                   Num(options.min_shaft_speed_rpm) + ", " +
                                   Num(options.max_shaft_speed_rpm) + "] rpm, got " + Num(rpm));
  const double duration_s = static_cast<double>(n) / fs;
  if (duration_s < options.min_duration_s)
    return Status::InvalidArgument("samples: window of " + Num(duration_s) +
                                   " s is shorter than the minimum " + Num(options.min_duration_s) +
                                   " s (" + std::to_string(n) + " samples at " + Num(fs) + " Hz)");
  const double fa = options.analysis_rate_hz;
  const size_t na = Resampler::OutputLength(n, fs, fa);
  if (na > options.max_samples)
    return Status::InvalidArgument(
        "samples: window of " + Num(duration_s) + " s exceeds the maximum of " +
        Num(static_cast<double>(options.max_samples) / fa) + " s (" +
        std::to_string(options.max_samples) + " samples at " + Num(fa) + " Hz)");
  bool constant = true;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(samples[i]))
      return Status::InvalidArgument("samples[" + std::to_string(i) + "] is " +
                                     (std::isnan(samples[i]) ? "NaN" : "infinite"));
    constant = constant && samples[i] == samples[0];
  }
  // A dead or saturated sensor: every index would be 0/0.
  if (constant) return Status::InvalidArgument("samples: all values are equal (no signal)");
  *na_out = na;
  return Status::Ok();
}

template <typename T>
Status FeatureExtractor::Impl::Extract(const T* samples, size_t n, double fs, double rpm,
                                       const BearingGeometry& bearing,
                                       const std::vector<double>* fixed_ar, Features* out) {
  if (out == nullptr) return Status::InvalidArgument("out is null");
  size_t na = 0;
  BDX_RETURN_IF_ERROR(CheckWindow(samples, n, fs, rpm, &na));
  if (fixed_ar != nullptr && (fixed_ar->empty() || 4 * fixed_ar->size() >= na)) {
    return Status::InvalidArgument("AR model of order " + std::to_string(fixed_ar->size()) +
                                   " cannot prewhiten a window of " + std::to_string(na) +
                                   " samples at the analysis rate");
  }
  const double fa = options.analysis_rate_hz;
  std::string error;
  if (!bearing.IsValid(&error)) return Status::InvalidArgument("bearing: " + error);

  Features f;
  f.frequencies = ComputeFaultFrequencies(bearing, rpm);
  enhanced_size = 0;  // the buffers below are overwritten: no trace until they all agree
  resampler.Resample(samples, n, fs, fa, resampled.data(), &resample_ws);
  f.kurtosis_input = Kurtosis(resampled.data(), na);

  size_t ne = 0;
  if (fixed_ar == nullptr) {
    ar.Fit(resampled.data(), na, ar_options);
    ne = ar.Residual(resampled.data(), na, residual.data());
    f.ar_order = ar.order();
  } else {
    const int p = static_cast<int>(fixed_ar->size());
    ne = FixedArResidual(fixed_ar->data(), p, resampled.data(), na, residual.data());
    f.ar_order = p;
  }
  f.kurtosis_ar = Kurtosis(residual.data(), ne);

  EvaResult eva_result;
  const size_t ny = eva.Run(residual.data(), ne, eva_options, enhanced.data(), &eva_result);
  if (ny == 0) return Status::Internal("EVA produced no output for a validated window");
  resampled_size = na;
  residual_size = ne;
  enhanced_size = ny;
  f.eva_filter_length = eva_result.length;
  f.kurtosis_enhanced = eva_result.kurtosis;

  f.indices = index.Compute(enhanced.data(), ny);
  envelope.Compute(enhanced.data(), ny, fa, f.frequencies, &f.envelope, &f.shaft_comb);
  wideband.Compute(samples, n, fs, f.frequencies, &f.wideband);
  wideband_analysed = f.wideband.analysed();
  *out = f;
  return Status::Ok();
}

FeatureExtractor::FeatureExtractor(const FeatureOptions& options) {
  std::string error;
  if (options.IsValid(&error)) {
    impl_ = std::make_unique<Impl>(options);
  } else {
    // Keep the options so that Extract can report why it refuses.
    invalid_options_error_ = error;
    options_ = options;
  }
}

FeatureExtractor::~FeatureExtractor() = default;

Status FeatureExtractor::Extract(const float* samples, size_t n, double sample_rate_hz,
                                 double shaft_speed_rpm, const BearingGeometry& bearing,
                                 Features* out) {
  if (!impl_) return Status::InvalidArgument("options: " + invalid_options_error_);
  return impl_->Extract(samples, n, sample_rate_hz, shaft_speed_rpm, bearing, nullptr, out);
}

Status FeatureExtractor::Extract(const double* samples, size_t n, double sample_rate_hz,
                                 double shaft_speed_rpm, const BearingGeometry& bearing,
                                 Features* out) {
  if (!impl_) return Status::InvalidArgument("options: " + invalid_options_error_);
  return impl_->Extract(samples, n, sample_rate_hz, shaft_speed_rpm, bearing, nullptr, out);
}

template <typename T>
Status FeatureExtractor::ExtractWithModel(const T* samples, size_t n, double sample_rate_hz,
                                          double shaft_speed_rpm, const BearingGeometry& bearing,
                                          const std::vector<double>* ar_coefficients,
                                          Features* out) {
  if (!impl_) return Status::InvalidArgument("options: " + invalid_options_error_);
  return impl_->Extract(samples, n, sample_rate_hz, shaft_speed_rpm, bearing, ar_coefficients, out);
}

Status FeatureExtractor::ExtractWithArModel(const float* samples, size_t n, double sample_rate_hz,
                                            double shaft_speed_rpm, const BearingGeometry& bearing,
                                            const std::vector<double>& ar_coefficients,
                                            Features* out) {
  return ExtractWithModel(samples, n, sample_rate_hz, shaft_speed_rpm, bearing, &ar_coefficients,
                          out);
}

Status FeatureExtractor::ExtractWithArModel(const double* samples, size_t n, double sample_rate_hz,
                                            double shaft_speed_rpm, const BearingGeometry& bearing,
                                            const std::vector<double>& ar_coefficients,
                                            Features* out) {
  return ExtractWithModel(samples, n, sample_rate_hz, shaft_speed_rpm, bearing, &ar_coefficients,
                          out);
}

Status FeatureExtractor::FitArModel(const float* samples, size_t n, double sample_rate_hz,
                                    double shaft_speed_rpm, std::vector<double>* ar_coefficients) {
  if (!impl_) return Status::InvalidArgument("options: " + invalid_options_error_);
  Impl& m = *impl_;
  size_t na = 0;
  BDX_RETURN_IF_ERROR(m.CheckWindow(samples, n, sample_rate_hz, shaft_speed_rpm, &na));
  m.resampler.Resample(samples, n, sample_rate_hz, m.options.analysis_rate_hz, m.resampled.data(),
                       &m.resample_ws);
  m.ar.Fit(m.resampled.data(), na, m.ar_options);
  ar_coefficients->assign(m.ar.coefficients(), m.ar.coefficients() + m.ar.order());
  return Status::Ok();
}

const FeatureOptions& FeatureExtractor::options() const {
  return impl_ ? impl_->options : options_;
}

const double* FeatureExtractor::enhanced() const {
  return impl_ ? impl_->enhanced.data() : nullptr;
}

size_t FeatureExtractor::enhanced_size() const { return impl_ ? impl_->enhanced_size : 0; }

FeatureExtractor::Trace FeatureExtractor::trace() const {
  Trace t;
  if (!impl_ || impl_->enhanced_size == 0) return t;
  const Impl& m = *impl_;
  t.sample_rate_hz = m.options.analysis_rate_hz;
  t.input = m.resampled.data();
  t.input_size = m.resampled_size;
  t.residual = m.residual.data();
  t.residual_size = m.residual_size;
  t.enhanced = m.enhanced.data();
  t.enhanced_size = m.enhanced_size;
  t.envelope_spectrum = m.envelope.spectrum();
  t.envelope_spectrum_size = m.envelope.spectrum_size();
  t.envelope_resolution_hz = m.envelope.resolution_hz();
  t.band_low_hz = m.envelope.band_low_hz();
  t.band_high_hz = m.envelope.band_high_hz();
  t.spectrum = m.index.amplitude_spectrum();
  t.spectrum_lines = static_cast<size_t>(m.index.lines());
  t.spectrum_resolution_hz = m.options.analysis_rate_hz / m.options.spectrum_segment;
  if (m.wideband_analysed && m.wideband.envelope() != nullptr) {
    const EnvelopeAnalyzer& w = *m.wideband.envelope();
    t.wideband_envelope_spectrum = w.spectrum();
    t.wideband_envelope_spectrum_size = w.spectrum_size();
    t.wideband_envelope_resolution_hz = w.resolution_hz();
  }
  return t;
}

}  // namespace bdx
