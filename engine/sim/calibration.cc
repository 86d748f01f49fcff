#include "engine/sim/calibration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <string>

namespace bdx {
namespace {

// In-place iterative radix-2 FFT (n a power of two).
void Fft(std::vector<std::complex<double>>* a) {
  const size_t n = a->size();
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap((*a)[i], (*a)[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> w = std::polar(1.0, -2 * M_PI / len);
    for (size_t i = 0; i < n; i += len) {
      std::complex<double> wk = 1;
      for (size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = (*a)[i + k], v = (*a)[i + k + len / 2] * wk;
        (*a)[i + k] = u + v;
        (*a)[i + k + len / 2] = u - v;
        wk *= w;
      }
    }
  }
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
  std::vector<std::complex<double>> buf(n);
  int segments = 0;
  for (size_t start = 0; start + n <= x.size(); start += n / 2, ++segments) {
    double mean = 0;
    for (size_t i = 0; i < n; ++i) mean += x[start + i] / n;
    for (size_t i = 0; i < n; ++i)
      buf[i] = (x[start + i] - mean) * (0.5 - 0.5 * std::cos(2 * M_PI * i / n));
    Fft(&buf);
    for (size_t k = lo; k <= hi; ++k) psd[k - lo] += std::norm(buf[k]);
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
  // Nelder–Mead (standard coefficients) from the start, initial steps of a factor e^0.7 ≈ 2.
  std::array<std::array<double, 3>, 4> simplex;
  simplex[0] = {std::log(std::max(start.rayleigh_alpha_1_s, 1e-3)),
                std::log(std::max(start.rayleigh_beta_s, 1e-12)), 0.0};
  for (int i = 1; i < 4; ++i) {
    simplex[i] = simplex[0];
    simplex[i][i - 1] += 0.7;
  }
  std::array<double, 4> f;
  for (int i = 0; i < 4; ++i) f[i] = cost(simplex[i]);
  if (!failure.ok()) return failure;
  out->j_divergence_start = f[0];
  while (evaluations < options.max_evaluations) {
    std::array<int, 4> idx = {0, 1, 2, 3};
    std::sort(idx.begin(), idx.end(), [&f](int a, int b) { return f[a] < f[b]; });
    const int best = idx[0], worst = idx[3], second = idx[2];
    if (f[worst] - f[best] <= 1e-6 * std::abs(f[best])) break;
    std::array<double, 3> centroid = {0, 0, 0};
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 3; ++d) centroid[d] += simplex[idx[i]][d] / 3;
    auto along = [&](double t) {
      std::array<double, 3> p;
      for (int d = 0; d < 3; ++d) p[d] = centroid[d] + t * (simplex[worst][d] - centroid[d]);
      return p;
    };
    const std::array<double, 3> reflected = along(-1);
    const double fr = cost(reflected);
    if (fr < f[best]) {
      const std::array<double, 3> expanded = along(-2);
      const double fe = cost(expanded);
      if (fe < fr)
        simplex[worst] = expanded, f[worst] = fe;
      else
        simplex[worst] = reflected, f[worst] = fr;
    } else if (fr < f[second]) {
      simplex[worst] = reflected, f[worst] = fr;
    } else {
      const std::array<double, 3> contracted = along(fr < f[worst] ? -0.5 : 0.5);
      const double fc = cost(contracted);
      if (fc < std::min(fr, f[worst])) {
        simplex[worst] = contracted, f[worst] = fc;
      } else {  // shrink toward the best
        for (int i = 0; i < 4; ++i) {
          if (i == best) continue;
          for (int d = 0; d < 3; ++d)
            simplex[i][d] = simplex[best][d] + 0.5 * (simplex[i][d] - simplex[best][d]);
          f[i] = cost(simplex[i]);
        }
      }
    }
    if (!failure.ok()) return failure;
  }
  const int best = static_cast<int>(std::min_element(f.begin(), f.end()) - f.begin());
  out->options = apply(simplex[best]);
  out->j_divergence = f[best];
  out->evaluations = evaluations;
  return Status::Ok();
}

}  // namespace bdx
