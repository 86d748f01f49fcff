#include "engine/dsp/resampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace bdx {
namespace {

std::vector<double> Tone(double f, double fs, size_t n, double amp = 1.0, double phase = 0.3) {
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = amp * std::sin(2 * M_PI * f * i / fs + phase);
  return x;
}

// Max |y − expected| over the interior (away from the zero-padded ends).
double InteriorError(const std::vector<double>& y, double f, double fs_out, size_t margin,
                     double amp = 1.0, double phase = 0.3) {
  double err = 0;
  for (size_t m = margin; m + margin < y.size(); ++m)
    err = std::max(err, std::fabs(y[m] - amp * std::sin(2 * M_PI * f * m / fs_out + phase)));
  return err;
}

double InteriorRms(const std::vector<double>& y, size_t margin) {
  double s = 0;
  size_t c = 0;
  for (size_t m = margin; m + margin < y.size(); ++m, ++c) s += y[m] * y[m];
  return std::sqrt(s / c);
}

TEST(Resampler, OutputLengthCoversTheInputSpan) {
  EXPECT_EQ(Resampler::OutputLength(48000, 48000, 12000), 12000u);
  EXPECT_EQ(Resampler::OutputLength(25600, 25600, 12000), 12000u);
  EXPECT_EQ(Resampler::OutputLength(1, 48000, 12000), 1u);
  EXPECT_EQ(Resampler::OutputLength(0, 48000, 12000), 0u);
  EXPECT_EQ(Resampler::OutputLength(8000, 8000, 12000), 11999u);
}

class ResamplerRates : public ::testing::TestWithParam<double> {};

TEST_P(ResamplerRates, ToneBelowNyquistKeepsAmplitudeAndFrequency) {
  const double fs_in = GetParam(), fs_out = 12000;
  const Resampler rs;
  for (double f : {97.0, 1000.0, 3100.0, 4900.0}) {
    if (f > 0.45 * fs_in) continue;
    const auto x = Tone(f, fs_in, static_cast<size_t>(fs_in));
    std::vector<double> y(Resampler::OutputLength(x.size(), fs_in, fs_out));
    rs.Resample(x.data(), x.size(), fs_in, fs_out, y.data());
    // Passband ripple of an 80 dB Kaiser design is ~1e-4; 2e-3 leaves room for the table.
    EXPECT_LT(InteriorError(y, f, fs_out, 2 * rs.half_length() + 2), 2e-3) << f << " Hz";
  }
}

class DecimationRates : public ::testing::TestWithParam<double> {};

TEST_P(DecimationRates, ToneAboveNewNyquistIsAttenuatedBy60Db) {
  const double fs_in = GetParam(), fs_out = 12000;
  const Resampler rs;
  for (double f : {6300.0, 7000.0, 9000.0, 11000.0, 20000.0}) {
    if (f >= 0.5 * fs_in) continue;
    const auto x = Tone(f, fs_in, static_cast<size_t>(fs_in));
    std::vector<double> y(Resampler::OutputLength(x.size(), fs_in, fs_out));
    rs.Resample(x.data(), x.size(), fs_in, fs_out, y.data());
    const double rms_in = 1.0 / std::sqrt(2.0);
    const double db = 20 * std::log10(InteriorRms(y, 2 * rs.half_length() + 2) / rms_in);
    EXPECT_LT(db, -60.0) << f << " Hz from " << fs_in << " Hz";
  }
}

INSTANTIATE_TEST_SUITE_P(CommonRates, ResamplerRates,
                         ::testing::Values(48000.0, 25600.0, 20000.0, 44100.0, 8000.0));
INSTANTIATE_TEST_SUITE_P(CommonRates, DecimationRates,
                         ::testing::Values(48000.0, 25600.0, 20000.0, 44100.0));

TEST(Resampler, PhaseTablesMatchDirectEvaluation) {
  const Resampler rs;
  ResampleWorkspace ws;
  // Rational ratios (phase tables), one the tables cannot hold (q > 1024: direct fallback),
  // and switching back and forth (tables rebuilt in place).
  for (double fs : {48000.0, 25600.0, 44100.0, 8000.0, 12345.678, 48000.0, 20000.0}) {
    const auto x = Tone(1234.5, fs, static_cast<size_t>(fs / 2));
    const std::vector<float> xf(x.begin(), x.end());
    const size_t n_out = Resampler::OutputLength(x.size(), fs, 12000);
    std::vector<double> direct(n_out), poly(n_out), poly_f(n_out), direct_f(n_out);
    rs.Resample(x.data(), x.size(), fs, 12000, direct.data());
    rs.Resample(x.data(), x.size(), fs, 12000, poly.data(), &ws);
    rs.Resample(xf.data(), xf.size(), fs, 12000, direct_f.data());
    rs.Resample(xf.data(), xf.size(), fs, 12000, poly_f.data(), &ws);
    for (size_t m = 0; m < n_out; ++m) {
      ASSERT_NEAR(poly[m], direct[m], 1e-12) << fs << " Hz, sample " << m;
      ASSERT_NEAR(poly_f[m], direct_f[m], 1e-12) << fs << " Hz, sample " << m;
    }
  }
}

TEST(Resampler, SameRateIsACopy) {
  const auto x = Tone(440, 12000, 1000);
  std::vector<double> y(1000);
  Resampler().Resample(x.data(), x.size(), 12000, 12000, y.data());
  EXPECT_EQ(x, y);
}

TEST(Resampler, FloatAndDoubleInputsAgree) {
  const auto x = Tone(700, 48000, 4800);
  std::vector<float> xf(x.begin(), x.end());
  std::vector<double> y1(1200), y2(1200);
  const Resampler rs;
  rs.Resample(x.data(), x.size(), 48000, 12000, y1.data());
  rs.Resample(xf.data(), xf.size(), 48000, 12000, y2.data());
  for (size_t i = 0; i < y1.size(); ++i) EXPECT_NEAR(y1[i], y2[i], 1e-6);
}

}  // namespace
}  // namespace bdx
