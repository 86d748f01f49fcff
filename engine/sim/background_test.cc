#include "engine/sim/background.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "engine/dsp/stats.h"
#include "engine/sim/calibration.h"

namespace bdx {
namespace {

constexpr double kFs = 12000;

// A record that is not an AR process of any order: white noise through two resonances
// (2nd-order sections, i.e. ARMA), a tone and a low-pass, as a machine's healthy spectrum.
std::vector<double> MachineLikeRecord(size_t n, uint64_t seed) {
  GaussianSource g(seed);
  std::vector<double> x(n);
  auto resonator = [](double f, double zeta) {
    const double r = std::exp(-zeta * 2 * M_PI * f / kFs), th = 2 * M_PI * f / kFs;
    return std::array<double, 2>{2 * r * std::cos(th), -r * r};
  };
  const auto r1 = resonator(1050, 0.03), r2 = resonator(3200, 0.08);
  double a1 = 0, a2 = 0, b1 = 0, b2 = 0, e1 = 0, lp = 0;
  for (size_t i = 0; i < n; ++i) {
    const double e = g.Next();
    const double a = r1[0] * a1 + r1[1] * a2 + e - e1;  // a zero at DC: not all-pole
    const double b = r2[0] * b1 + r2[1] * b2 + 0.6 * e;
    a2 = a1, a1 = a, b2 = b1, b1 = b, e1 = e;
    lp = 0.7 * lp + 0.3 * (0.3 * a + b);
    x[i] = lp + 0.5 * std::sin(2 * M_PI * 2100 * i / kFs);
  }
  return x;
}

// Welch band levels (dB of the mean PSD) in 250 Hz bands over [500, 5500) Hz.
std::vector<double> BandLevelsDb(const std::vector<double>& x) {
  CalibrationOptions o;
  o.min_hz = 500;
  o.max_hz = 5500;
  std::vector<double> lines;
  EXPECT_TRUE(BandSpectrum(x, kFs, o, &lines).ok());
  const double df = kFs / o.segment;
  const double f0 = std::ceil(o.min_hz / df) * df;
  std::vector<double> levels;
  for (double lo = 500; lo < 5500 - 1; lo += 250) {
    double e = 0;
    int n = 0;
    for (size_t k = 0; k < lines.size(); ++k) {
      const double f = f0 + k * df;
      if (f >= lo && f < lo + 250) e += lines[k] * lines[k], ++n;
    }
    levels.push_back(10 * std::log10(e / n));
  }
  return levels;
}

TEST(ArProcessGain, MatchesClosedFormVariances) {
  double v = 0;
  ASSERT_TRUE(ArProcessGain({}, &v).ok());
  EXPECT_DOUBLE_EQ(v, 1);
  ASSERT_TRUE(ArProcessGain({0.5}, &v).ok());
  EXPECT_NEAR(v, 1 / (1 - 0.25), 1e-12);
  // AR(2) x = a1 x₋₁ + a2 x₋₂ + e: var = (1 − a2) / ((1 + a2)((1 − a2)² − a1²)).
  const double a1 = 1.2, a2 = -0.6;
  ASSERT_TRUE(ArProcessGain({a1, a2}, &v).ok());
  EXPECT_NEAR(v, (1 - a2) / ((1 + a2) * ((1 - a2) * (1 - a2) - a1 * a1)), 1e-12);
}

TEST(ArProcessGain, RejectsUnstableFilters) {
  double v = 0;
  EXPECT_EQ(ArProcessGain({1.2}, &v).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(ArProcessGain({0, 1.0}, &v).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(ArProcessGain({2.0, -0.99}, &v).code(), Status::Code::kInvalidArgument);  // root > 1
  EXPECT_EQ(ArProcessGain({std::nan("")}, &v).code(), Status::Code::kInvalidArgument);
}

TEST(FitBackgroundAr, RecoversAKnownArProcess) {
  std::vector<double> x(120000, 0.0);
  ASSERT_TRUE(AddArBackground({1.2, -0.6}, 1.0, 7, &x).ok());
  BackgroundFitOptions o;
  o.min_order = 1;
  o.max_order = 8;
  std::vector<double> ar;
  ASSERT_TRUE(FitBackgroundAr(x, o, &ar).ok());
  ASSERT_GE(ar.size(), 2u);
  EXPECT_NEAR(ar[0], 1.2, 0.02);
  EXPECT_NEAR(ar[1], -0.6, 0.02);
  for (size_t k = 2; k < ar.size(); ++k) EXPECT_NEAR(ar[k], 0, 0.02) << k;
}

TEST(AddArBackground, HasTheRequestedRmsAndIsDeterministicBySeed) {
  const std::vector<double> ar = {1.2, -0.6};
  std::vector<double> a(120000, 0.0), b(120000, 0.0), c(120000, 0.0);
  ASSERT_TRUE(AddArBackground(ar, 0.07, 11, &a).ok());
  ASSERT_TRUE(AddArBackground(ar, 0.07, 11, &b).ok());
  ASSERT_TRUE(AddArBackground(ar, 0.07, 12, &c).ok());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NEAR(StandardDeviation(a.data(), a.size()), 0.07, 0.07 * 0.03);
  // Adds to what is there.
  std::vector<double> d(120000, 1.0);
  ASSERT_TRUE(AddArBackground(ar, 0.07, 11, &d).ok());
  EXPECT_NEAR(d[500] - 1.0, a[500], 1e-15);
}

TEST(AddArBackground, EmptyModelIsWhiteNoise) {
  std::vector<double> x(120000, 0.0);
  ASSERT_TRUE(AddArBackground({}, 0.5, 3, &x).ok());
  EXPECT_NEAR(StandardDeviation(x.data(), x.size()), 0.5, 0.01);
  double lag1 = 0, lag0 = 0;
  for (size_t i = 1; i < x.size(); ++i) lag1 += x[i] * x[i - 1], lag0 += x[i] * x[i];
  EXPECT_LT(std::fabs(lag1 / lag0), 0.01);
  GaussianSource g(3);
  EXPECT_DOUBLE_EQ(x[0], 0.5 * g.Next());
}

// The background made from the fitted model has the record's spectrum: every 250 Hz band of
// 500–5500 Hz within 2 dB of the record's Welch estimate (another seed, so not a copy).
TEST(FitBackgroundAr, BackgroundSpectrumMatchesTheRecordsWelchSpectrum) {
  const std::vector<double> record = MachineLikeRecord(30000, 5);
  std::vector<double> ar;
  ASSERT_TRUE(FitBackgroundAr(record, BackgroundFitOptions(), &ar).ok());
  std::vector<double> background(30000, 0.0);
  const double rms = StandardDeviation(record.data(), record.size());
  ASSERT_TRUE(AddArBackground(ar, rms, 99, &background).ok());
  EXPECT_NEAR(StandardDeviation(background.data(), background.size()), rms, 0.05 * rms);
  const std::vector<double> want = BandLevelsDb(record), got = BandLevelsDb(background);
  ASSERT_EQ(want.size(), got.size());
  double spread =
      *std::max_element(want.begin(), want.end()) - *std::min_element(want.begin(), want.end());
  EXPECT_GT(spread, 20) << "the test record must be strongly coloured";
  for (size_t b = 0; b < want.size(); ++b)
    EXPECT_NEAR(got[b], want[b], 2.0) << "band from " << 500 + 250 * b << " Hz";
}

TEST(FitBackgroundAr, RejectsShortOrConstantRecords) {
  std::vector<double> ar;
  EXPECT_FALSE(FitBackgroundAr(std::vector<double>(100, 1.0), {}, &ar).ok());
  EXPECT_FALSE(FitBackgroundAr(std::vector<double>(5000, 1.0), {}, &ar).ok());
  BackgroundFitOptions bad;
  bad.max_order = 2;
  EXPECT_FALSE(FitBackgroundAr(std::vector<double>(5000, 1.0), bad, &ar).ok());
}

// Record = a model part (a strong narrow-band vibration at 1.5 kHz) + a known coloured
// background. The residual fit finds the background alone: its RMS within 5 % and its spectrum
// within 2 dB in every band, also in the model's band, where the plain fit on the record is
// far above it.
TEST(FitResidualBackgroundAr, RecoversTheBackgroundUnderTheModelsPart) {
  const size_t n = 60000;
  std::vector<double> background(n, 0.0), model(n, 0.0);
  const std::vector<double> truth = {0.9, -0.5, 0.1};
  ASSERT_TRUE(AddArBackground(truth, 0.05, 21, &background).ok());
  GaussianSource g(4);
  const double r = std::exp(-0.02 * 2 * M_PI * 1500 / kFs), th = 2 * M_PI * 1500 / kFs;
  double y1 = 0, y2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double y = 2 * r * std::cos(th) * y1 - r * r * y2 + 0.02 * g.Next();
    y2 = y1, y1 = y, model[i] = y;
  }
  std::vector<double> record(n);
  for (size_t i = 0; i < n; ++i) record[i] = model[i] + background[i];
  std::vector<double> ar, plain;
  double rms = 0;
  ASSERT_TRUE(FitResidualBackgroundAr(record, model, BackgroundFitOptions(), &ar, &rms).ok());
  EXPECT_NEAR(rms, 0.05, 0.05 * 0.05);
  ASSERT_TRUE(FitBackgroundAr(record, BackgroundFitOptions(), &plain).ok());
  std::vector<double> fitted(n, 0.0), plain_bg(n, 0.0);
  ASSERT_TRUE(AddArBackground(ar, rms, 5, &fitted).ok());
  ASSERT_TRUE(AddArBackground(plain, StandardDeviation(record.data(), n), 5, &plain_bg).ok());
  const std::vector<double> want = BandLevelsDb(background), got = BandLevelsDb(fitted),
                            whole = BandLevelsDb(plain_bg);
  for (size_t b = 0; b < want.size(); ++b)
    EXPECT_NEAR(got[b], want[b], 2.0) << "band from " << 500 + 250 * b << " Hz";
  EXPECT_GT(whole[4] - want[4], 6) << "the 1.5 kHz band: the plain fit carries the model's part";
}

}  // namespace
}  // namespace bdx
