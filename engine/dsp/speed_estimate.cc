#include "engine/dsp/speed_estimate.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/dsp/fft.h"

namespace bdx {
namespace {

// Amplitude of the zero-padded spectrum of `x` less `mean` (Hann window): bins 0..N/2.
std::vector<double> AmplitudeSpectrum(const std::vector<double>& x, double mean, size_t fft_n) {
  const size_t n = x.size();
  AlignedVector<double> in(fft_n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const double w =
        0.5 - 0.5 * std::cos(2 * M_PI * static_cast<double>(i) / static_cast<double>(n));
    in[i] = (x[i] - mean) * w;
  }
  const RealFft fft(fft_n);
  AlignedVector<Complex> out(fft.bins());
  fft.Forward(in.data(), out.data());
  std::vector<double> amplitude(out.size());
  for (size_t k = 0; k < out.size(); ++k) amplitude[k] = std::abs(out[k]);
  return amplitude;
}

// Amplitude at frequency f_hz, linearly interpolated between the zero-padded bins (0 beyond
// the spectrum): the main lobe's top, so a candidate scores most where its line really is.
double LineAt(const std::vector<double>& a, double f_hz, double bin_hz) {
  const double pos = f_hz / bin_hz;
  const size_t k = static_cast<size_t>(pos);
  if (pos < 1 || k + 1 >= a.size()) return 0;
  const double frac = pos - static_cast<double>(k);
  return (1 - frac) * a[k] + frac * a[k + 1];
}

// Adds to `score` (one entry per candidate) the prominence of the line `order` × f_r in `a`:
// log of the line over kNoiseRatio × its median across the candidates (≥ 0), so that each line
// counts by how much it stands out of its own neighbourhood and noise bins count nothing (the
// amplitude of a noise bin exceeds 3× its median with probability e^(−9 ln2) ≈ 0.2 %).
constexpr double kNoiseRatio = 3.0;

void AddFamily(const std::vector<double>& a, double bin_hz, const std::vector<double>& fr_hz,
               double order, std::vector<double>* score, std::vector<double>* scratch) {
  std::vector<double>& line = *scratch;
  line.resize(fr_hz.size());
  for (size_t c = 0; c < fr_hz.size(); ++c) line[c] = LineAt(a, order * fr_hz[c], bin_hz);
  std::vector<double> sorted = line;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  if (!(median > 0)) return;
  for (size_t c = 0; c < fr_hz.size(); ++c)
    (*score)[c] += std::max(0.0, std::log(line[c] / (kNoiseRatio * median)));
}

}  // namespace

bool SpeedEstimateOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(search_fraction > 0 && search_fraction <= 0.5))
    return fail("search_fraction must be in (0, 0.5]");
  if (!(step_fraction > 0 && step_fraction <= 0.01))
    return fail("step_fraction must be in (0, 0.01]");
  if (shaft_harmonics < 1 || shaft_harmonics > 64)
    return fail("shaft_harmonics must be in [1, 64]");
  if (fault_harmonics < 0 || fault_harmonics > 16)
    return fail("fault_harmonics must be in [0, 16]");
  if (zero_pad < 1 || zero_pad > 16) return fail("zero_pad must be in [1, 16]");
  return true;
}

Status EstimateShaftSpeed(const float* samples, size_t n, double fs_hz, double nominal_rpm,
                          const BearingGeometry& bearing, const SpeedEstimateOptions& options,
                          SpeedEstimate* out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("speed estimate options: " + error);
  if (samples == nullptr || n < 16)
    return Status::InvalidArgument("too few samples to estimate the speed");
  if (!(fs_hz > 0) || !std::isfinite(fs_hz))
    return Status::InvalidArgument("sample rate must be > 0");
  if (!(nominal_rpm > 0) || !std::isfinite(nominal_rpm)) {
    return Status::InvalidArgument("nominal shaft speed must be > 0 rpm");
  }
  const double nominal_hz = nominal_rpm / 60.0;
  // The shaft harmonic N moves by N × step per candidate: it must move by a bin or less.
  const double duration_s = static_cast<double>(n) / fs_hz;
  if (duration_s * nominal_hz * options.search_fraction < 1.0) {
    return Status::InvalidArgument(
        "the window is too short to estimate the speed: it must hold at least 1/search_fraction "
        "shaft revolutions");
  }
  const size_t fft_n = NextPowerOfTwo(n) * static_cast<size_t>(options.zero_pad);
  const double bin_hz = fs_hz / static_cast<double>(fft_n);
  // The signal and its square (the squared envelope's low-frequency content), mean removed.
  std::vector<double> x(samples, samples + n), squared(n);
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  double squared_mean = 0;
  for (size_t i = 0; i < n; ++i) {
    squared[i] = (x[i] - mean) * (x[i] - mean);
    squared_mean += squared[i];
  }
  squared_mean /= static_cast<double>(n);
  const std::vector<double> spectrum = AmplitudeSpectrum(x, mean, fft_n);
  const std::vector<double> envelope = AmplitudeSpectrum(squared, squared_mean, fft_n);

  std::vector<double> fr_hz;
  const int half = static_cast<int>(std::ceil(options.search_fraction / options.step_fraction));
  for (int c = -half; c <= half; ++c) fr_hz.push_back(nominal_hz * (1 + c * options.step_fraction));
  std::vector<double> score(fr_hz.size(), 0.0), scratch;
  // The shaft family, in the spectrum (unbalance, misalignment) and in the envelope (the
  // once-per-revolution modulation of an inner-race or ball train): it tells apart two fault
  // families whose orders lie within the search of each other (e.g. BPFI and 2×BSF).
  for (int k = 1; k <= options.shaft_harmonics; ++k) {
    AddFamily(spectrum, bin_hz, fr_hz, k, &score, &scratch);
    AddFamily(envelope, bin_hz, fr_hz, k, &score, &scratch);
  }
  // A damaged bearing shows one fault family: the best family counts, not their sum, so that
  // a line of one family is not also claimed by another's harmonic nearby (2×BPFI ≈ 3×BPFO).
  const FaultFrequencies per_hz = ComputeFaultFrequencies(bearing, 60.0);  // orders of f_r
  std::vector<double> best_family(fr_hz.size(), 0.0), family;
  for (double order : {per_hz.bpfo_hz, per_hz.bpfi_hz, 2 * per_hz.bsf_hz}) {
    family.assign(fr_hz.size(), 0.0);
    for (int m = 1; m <= options.fault_harmonics; ++m) {
      AddFamily(envelope, bin_hz, fr_hz, m * order, &family, &scratch);
      if (order == per_hz.bpfi_hz) {  // an inner race turns with the shaft: ± f_r sidebands
        AddFamily(envelope, bin_hz, fr_hz, m * order - 1, &family, &scratch);
        AddFamily(envelope, bin_hz, fr_hz, m * order + 1, &family, &scratch);
      }
    }
    for (size_t c = 0; c < fr_hz.size(); ++c) best_family[c] = std::max(best_family[c], family[c]);
  }
  for (size_t c = 0; c < fr_hz.size(); ++c) score[c] += best_family[c];
  const size_t best =
      static_cast<size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  double elsewhere = 0;
  for (size_t c = 0; c < fr_hz.size(); ++c) {
    if (std::abs(fr_hz[c] - fr_hz[best]) > 0.01 * nominal_hz)
      elsewhere = std::max(elsewhere, score[c]);
  }
  out->shaft_speed_rpm = 60.0 * fr_hz[best];
  // Unique (nothing elsewhere scores as well) and strong (a total prominence of
  // kStrongScore, e.g. two lines 7x over 3x their median, counts fully): white noise can give
  // a unique but faint best.
  constexpr double kStrongScore = 4.0;
  out->confidence = score[best] > 0 ? std::clamp(1.0 - elsewhere / score[best], 0.0, 1.0) *
                                          std::min(1.0, score[best] / kStrongScore)
                                    : 0.0;
  return Status::Ok();
}

}  // namespace bdx
