// Convergence of the default integration step (simulator_options.h, mode_steps and
// max_step_s): a 12 kHz record at the default step against the same record at a step ≥ 6×
// finer. Central difference is second order, so the finer record is the reference; the
// default must keep the quantities the database uses — RMS, the band spectrum the frequency
// indices are made of, the impulse factor — within the tolerances below.
#include <fftw3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "engine/sim/bearing_model.h"
#include "engine/sim/simulate.h"

namespace bdx {
namespace {

double Rms(const std::vector<double>& y) {
  double s = 0;
  for (double v : y) s += v * v;
  return std::sqrt(s / y.size());
}

double ImpulseFactor(const std::vector<double>& y) {
  double peak = 0, mean_abs = 0;
  for (double v : y) peak = std::max(peak, std::abs(v)), mean_abs += std::abs(v);
  return peak / (mean_abs / y.size());
}

// Power (Hann window) in 500-Hz bands from 500 Hz to 5.5 kHz, the calibration's band.
std::vector<double> BandPowers(const std::vector<double>& x, double fs) {
  const int n = static_cast<int>(x.size());
  std::vector<double> in(n);
  std::vector<std::complex<double>> out(n / 2 + 1);
  fftw_plan p = fftw_plan_dft_r2c_1d(n, in.data(), reinterpret_cast<fftw_complex*>(out.data()),
                                     FFTW_ESTIMATE);
  for (int i = 0; i < n; ++i) in[i] = x[i] * (0.5 - 0.5 * std::cos(2 * M_PI * i / n));
  fftw_execute(p);
  fftw_destroy_plan(p);
  std::vector<double> bands(10, 0.0);
  for (size_t k = 0; k < out.size(); ++k) {
    const int b = static_cast<int>(k * fs / n / 500) - 1;
    if (b >= 0 && b < 10) bands[b] += std::norm(out[k]);
  }
  return bands;
}

struct Case {
  Location location;
  double rms_tol, band_db_tol, impulse_tol;
};

TEST(StepConvergence, DefaultStepConvergesToAMuchFinerStep) {
  // Measured (0.5 s records): RMS within 1.4 %, bands within 0.3 dB, impulse factor within
  // 1.2 %; the tolerances leave room for other seeds and platforms. (Wider pits, 0.5 mm and
  // up, give up to 2.5 % and 0.7 dB; a 0.5 mm ball pit's record is chaotic under any step
  // change, even halving the old default moved it by 0.8 dB.)
  const std::vector<Case> cases = {{Location::kNone, 0.01, 0.3, 0.02},
                                   {Location::kInnerRace, 0.02, 0.5, 0.03},
                                   {Location::kOuterRace, 0.02, 0.5, 0.03},
                                   {Location::kBall, 0.02, 0.5, 0.03}};
  for (const Case& c : cases) {
    SimulationRequest r;
    ASSERT_TRUE(FindBearing("6205-2RS", &r.bearing).ok());
    r.duration_s = 0.5;
    r.sample_rate_hz = 12000;
    if (c.location != Location::kNone) {
      DefectSpec d;
      d.location = c.location;
      d.width_mm = 0.1778;
      r.defects.push_back(d);
    }
    const SimulatorOptions coarse_options;
    SimulatorOptions fine_options;
    fine_options.mode_steps = 40;
    fine_options.max_step_s = 4e-6;
    BearingModel coarse, fine;
    ASSERT_TRUE(BearingModel::Create(r, coarse_options, &coarse).ok());
    ASSERT_TRUE(BearingModel::Create(r, fine_options, &fine).ok());
    const std::string what = "location " + std::to_string(static_cast<int>(c.location));
    EXPECT_EQ(coarse.steps_per_sample(), 18) << what;  // the step this test vouches for
    ASSERT_GE(fine.steps_per_sample(), 6 * coarse.steps_per_sample()) << what;
    std::vector<double> a, b;
    SimulationState sa(coarse), sb(fine);
    ASSERT_TRUE(RunSimulation(coarse, &sa, &a).ok());
    ASSERT_TRUE(RunSimulation(fine, &sb, &b).ok());
    EXPECT_NEAR(Rms(a) / Rms(b), 1.0, c.rms_tol) << what;
    EXPECT_NEAR(ImpulseFactor(a) / ImpulseFactor(b), 1.0, c.impulse_tol) << what;
    const std::vector<double> pa = BandPowers(a, r.sample_rate_hz);
    const std::vector<double> pb = BandPowers(b, r.sample_rate_hz);
    for (size_t k = 0; k < pa.size(); ++k)
      EXPECT_NEAR(10 * std::log10(pa[k] / pb[k]), 0.0, c.band_db_tol)
          << what << ", band " << 500 * (k + 1) << " Hz";
  }
}

}  // namespace
}  // namespace bdx
