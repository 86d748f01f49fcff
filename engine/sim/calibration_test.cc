#include "engine/sim/calibration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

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

TEST(ContinuousSpectrum, DropsAToneAndKeepsTheFloorUnderIt) {
  // A sine at 4.2 kHz on white noise through nothing: the raw lines show the tone 30× above
  // the floor, the continuous part (300 Hz running median) the flat floor.
  const double fs = 12000;
  std::vector<double> x(48000);  // 4 s
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.01);
  for (size_t i = 0; i < x.size(); ++i)
    x[i] = noise(rng) + 0.2 * std::sin(2 * M_PI * 4200 * static_cast<double>(i) / fs);
  CalibrationOptions o;
  std::vector<double> lines;
  ASSERT_TRUE(BandSpectrum(x, fs, o, &lines).ok());
  EXPECT_EQ(ContinuousSpectrum(lines, fs, o), lines);  // tone_window_hz 0: the raw lines
  o.tone_window_hz = 300;
  const std::vector<double> c = ContinuousSpectrum(lines, fs, o);
  ASSERT_EQ(c.size(), lines.size());
  const double line_hz = fs / o.segment;
  const auto tone = static_cast<size_t>(std::lround((4200 - o.min_hz) / line_hz));
  double floor = 0;
  for (size_t k = 0; k < 40; ++k) floor += lines[k] / 40;
  EXPECT_GT(*std::max_element(lines.begin() + tone - 2, lines.begin() + tone + 3), 30 * floor);
  for (size_t k = 0; k < c.size(); ++k) EXPECT_NEAR(c[k], floor, 0.3 * floor) << k;
}

TEST(ScaledJDivergence, IsTheMinimumOverTheScaleFactor) {
  const std::vector<double> a = {1, 2, 4, 0.5, 3}, b = {2, 2, 1, 1, 0.7};
  double c = 0;
  const double j = ScaledJDivergence(a, b, &c);
  double best = 1e300, best_c = 0;
  for (double x = 0.01; x < 10; x *= 1.0001) {
    std::vector<double> s = a;
    for (double& v : s) v *= x;
    if (JDivergence(s, b) < best) best = JDivergence(s, b), best_c = x;
  }
  EXPECT_NEAR(j, best, 1e-6);
  EXPECT_NEAR(c, best_c, 1e-3 * best_c);
  std::vector<double> a3 = a;
  for (double& v : a3) v *= 3.7;
  EXPECT_NEAR(ScaledJDivergence(a3, a), 0, 1e-12);  // the scale alone costs nothing
}

SimulationRequest HealthyRequest() {
  SimulationRequest r;
  EXPECT_TRUE(FindBearing("6205-2RS", &r.bearing).ok());
  r.duration_s = 0.4;
  return r;
}

// A known path (stiffer support, other damping, a mount at 3.3 kHz) seen at an arbitrary
// scale: the fit from the defaults finds it.
TEST(FitTransferPath, RecoversAKnownPath) {
  const SimulationRequest r = HealthyRequest();
  SimulatorOptions truth;
  truth.support_radial_stiffness_n_m *= 1.6;
  truth.support_tangential_stiffness_n_m *= 1.6;
  truth.rayleigh_alpha_1_s = 150;
  truth.rayleigh_beta_s = 2.5e-6;
  truth.sensor_mount_hz = 3300;
  truth.sensor_mount_damping_ratio = 0.06;
  CalibrationOptions o;
  o.global_evaluations = 300;
  o.local_max_evaluations = 1000;
  o.own_excess_weight = 0;  // the target is a bare path, at an arbitrary scale
  std::vector<double> target;
  ASSERT_TRUE(TransferPathSpectrum(r, truth, o, &target).ok());
  for (double& v : target) v *= 3.7e-3;
  CalibrationResult result;
  ASSERT_TRUE(FitTransferPath(r, target, SimulatorOptions(), o, &result).ok());
  EXPECT_LT(result.j_divergence, 1e-3 * result.j_divergence_start)
      << "start " << result.j_divergence_start << " end " << result.j_divergence;
  EXPECT_TRUE(result.local_converged);
  EXPECT_EQ(result.evaluations, 1 + result.global_evaluations + result.local_evaluations);
  EXPECT_LE(result.global_evaluations, o.global_evaluations);
  EXPECT_NEAR(result.options.sensor_mount_hz / truth.sensor_mount_hz, 1.0, 0.02);
  // The mount's ζ trades against the ring's damping near it; the path itself is what must
  // match: every line within 0.5 dB of the truth's at the fitted scale.
  std::vector<double> fitted;
  ASSERT_TRUE(TransferPathSpectrum(r, result.options, o, &fitted).ok());
  double c = 0;
  ScaledJDivergence(fitted, target, &c);
  for (size_t k = 0; k < fitted.size(); k += 4)
    EXPECT_NEAR(20 * std::log10(c * fitted[k] / target[k]), 0, 0.5) << "line " << k;
  EXPECT_NEAR(result.options.support_radial_stiffness_n_m / truth.support_radial_stiffness_n_m, 1.0,
              0.1);
}

// A housing whose wall is thinner than the assumed one (29 mm outer radius against 36: its
// ovalling modes come into band): fitted with the housing free, the path finds the wall.
TEST(FitTransferPath, RecoversTheHousingWallOfAKnownPath) {
  const SimulationRequest r = HealthyRequest();
  SimulatorOptions truth;
  truth.housing_outer_radius_mm = 29;
  truth.sensor_mount_hz = 3300;
  truth.sensor_mount_damping_ratio = 0.06;
  CalibrationOptions o;
  o.global_evaluations = 200;
  o.local_max_evaluations = 400;
  o.own_excess_weight = 0;
  o.housing_min_outer_radius_mm = 25;
  o.housing_max_outer_radius_mm = 40;
  std::vector<double> target;
  ASSERT_TRUE(TransferPathSpectrum(r, truth, o, &target).ok());
  CalibrationResult result;
  ASSERT_TRUE(FitTransferPath(r, target, SimulatorOptions(), o, &result).ok());
  EXPECT_LT(result.j_divergence, 1e-2 * result.j_divergence_start)
      << "start " << result.j_divergence_start << " end " << result.j_divergence;
  EXPECT_NEAR(result.options.housing_outer_radius_mm, 29, 1.0)
      << "J " << result.j_divergence_start << " -> " << result.j_divergence;
  // Without the housing free the same budget does not reach that path.
  CalibrationOptions rigid = o;
  rigid.housing_min_outer_radius_mm = rigid.housing_max_outer_radius_mm = 0;
  CalibrationResult kept;
  ASSERT_TRUE(FitTransferPath(r, target, SimulatorOptions(), rigid, &kept).ok());
  EXPECT_EQ(kept.options.housing_outer_radius_mm, SimulatorOptions().housing_outer_radius_mm);
  EXPECT_GT(kept.j_divergence, 10 * result.j_divergence)
      << "housing free " << result.j_divergence << ", held " << kept.j_divergence;
}

TEST(CalibrationOptions, RejectsAHousingRangeThatIsNotAnInterval) {
  CalibrationOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.housing_min_outer_radius_mm = 30;
  o.housing_max_outer_radius_mm = 28;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("housing_min_outer_radius_mm"), std::string::npos) << error;
  o.housing_max_outer_radius_mm = 0;  // one bound alone
  EXPECT_FALSE(o.IsValid(&error));
}

TEST(FitTransferPath, ASearchTooShortToImproveReturnsTheStart) {
  // The start is the truth; two evaluations a stage from mid-box cannot do better, and the
  // result must not be worse than what it was given.
  const SimulationRequest r = HealthyRequest();
  CalibrationOptions o;
  o.global_evaluations = 2;
  o.local_max_evaluations = 2;
  o.own_excess_weight = 0;
  SimulatorOptions truth;
  truth.sensor_mount_hz = 3300;
  truth.sensor_mount_damping_ratio = 0.06;
  std::vector<double> target;
  ASSERT_TRUE(TransferPathSpectrum(r, truth, o, &target).ok());
  CalibrationResult result;
  ASSERT_TRUE(FitTransferPath(r, target, truth, o, &result).ok());
  EXPECT_TRUE(result.kept_start);
  EXPECT_LE(result.j_divergence, result.j_divergence_start);
  EXPECT_EQ(result.options.sensor_mount_hz, 3300);
  EXPECT_EQ(result.options.rayleigh_alpha_1_s, truth.rayleigh_alpha_1_s);
}

// A "recording": the known model's healthy record plus a coloured background. The calibration
// lowers the path J, fits a stable background, and its coloured row is closer to the
// recording than a white one.
TEST(Calibration, FitsPathAndBackgroundOfASyntheticRecording) {
  SimulationRequest r = HealthyRequest();
  r.duration_s = 3;
  SimulatorOptions truth;
  truth.sensor_mount_hz = 2800;
  truth.sensor_mount_damping_ratio = 0.1;
  r.noise_g_rms = 0.05;
  r.noise_ar = {1.3, -0.8, 0.2};
  r.seed = 77;
  std::vector<double> measured;
  ASSERT_TRUE(SimulateAcceleration(r, truth, &measured).ok());
  r.noise_g_rms = 0;
  r.noise_ar.clear();
  CalibrationOptions o;
  o.global_evaluations = 150;
  o.local_max_evaluations = 150;
  o.row_s = 2;
  CalibrationResult result;
  ASSERT_TRUE(CalibrateToHealthyRecording(r, measured, SimulatorOptions(), o, &result).ok());
  EXPECT_LT(result.j_divergence + result.own_excess,
            result.j_divergence_start + result.own_excess_start);
  EXPECT_FALSE(result.background_ar.empty());
  double gain = 0;
  EXPECT_TRUE(ArProcessGain(result.background_ar, &gain).ok());
  // The spectral residual's RMS is close to the RMS gap (they differ where the fitted model
  // exceeds the recording in some band, and by the Welch estimates' scatter).
  const double gap = std::sqrt(result.measured_rms_g * result.measured_rms_g -
                               result.simulated_rms_g * result.simulated_rms_g);
  EXPECT_NEAR(result.noise_g_rms, gap, 0.1 * gap);
  EXPECT_LT(result.j_row, 0.5 * result.j_row_white)
      << "coloured " << result.j_row << " white " << result.j_row_white;
  ASSERT_EQ(result.bands.size(), 5u);
  for (const BandFit& b : result.bands) EXPECT_LT(b.lo_hz, b.hi_hz);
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
