#include "engine/sim/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace bdx {
namespace {

TEST(JDivergence, IsZeroForEqualSpectraAndMatchesEquation15) {
  const std::vector<double> a = {1, 2, 4}, b = {2, 2, 1};
  EXPECT_DOUBLE_EQ(JDivergence(a, a), 0);
  // 1/(2·3) [(0.5 + 2 − 2) + 0 + (4 + 0.25 − 2)] = 2.75 / 6
  EXPECT_NEAR(JDivergence(a, b), 2.75 / 6, 1e-15);
  EXPECT_DOUBLE_EQ(JDivergence(a, b), JDivergence(b, a));
}

TEST(BandSpectrum, FindsASineInItsBin) {
  CalibrationOptions o;
  const double fs = 12000, f0 = 3000;
  std::vector<double> x(12000);
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2 * M_PI * f0 * i / fs);
  std::vector<double> lines;
  ASSERT_TRUE(BandSpectrum(x, fs, o, &lines).ok());
  const size_t lo = static_cast<size_t>(std::ceil(o.min_hz * o.segment / fs));
  const size_t peak = std::max_element(lines.begin(), lines.end()) - lines.begin();
  EXPECT_EQ(peak + lo, static_cast<size_t>(f0 * o.segment / fs));
}

TEST(Calibration, RecoversTheHousingOfASimulatedRecording) {
  // "Measured": the model with a stiffer support and more damping than the defaults.
  SimulationRequest r;
  ASSERT_TRUE(FindBearing("6205-2RS", &r.bearing).ok());
  r.duration_s = 0.4;
  SimulatorOptions truth;
  truth.support_radial_stiffness_n_m *= 1.6;
  truth.support_tangential_stiffness_n_m *= 1.6;
  truth.rayleigh_alpha_1_s = 150;
  truth.rayleigh_beta_s = 2.5e-6;
  std::vector<double> measured;
  ASSERT_TRUE(SimulateAcceleration(r, truth, &measured).ok());
  CalibrationOptions o;
  o.record_s = 0.4;
  o.max_evaluations = 45;
  CalibrationResult result;
  ASSERT_TRUE(CalibrateToHealthyRecording(r, measured, SimulatorOptions(), o, &result).ok());
  EXPECT_LT(result.j_divergence, 0.1 * result.j_divergence_start)
      << "start " << result.j_divergence_start << " end " << result.j_divergence;
  EXPECT_NEAR(result.options.support_radial_stiffness_n_m / truth.support_radial_stiffness_n_m, 1.0,
              0.1);
  EXPECT_LE(result.evaluations, o.max_evaluations + 3);
}

TEST(Calibration, RefusesAFaultyRequest) {
  SimulationRequest r;
  ASSERT_TRUE(FindBearing("6205-2RS", &r.bearing).ok());
  r.defects.push_back(DefectSpec());
  CalibrationResult result;
  EXPECT_EQ(CalibrateToHealthyRecording(r, std::vector<double>(4096, 0.0), SimulatorOptions(),
                                        CalibrationOptions(), &result)
                .code(),
            Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
