#include "engine/dsp/band_power.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace bdx {
namespace {

std::vector<double> Sines(double fs_hz, double seconds,
                          const std::vector<std::pair<double, double>>& hz_amplitude) {
  std::vector<double> x(static_cast<size_t>(fs_hz * seconds), 0.0);
  for (size_t i = 0; i < x.size(); ++i)
    for (const auto& [f, a] : hz_amplitude) x[i] += a * std::sin(2 * M_PI * f * i / fs_hz);
  return x;
}

TEST(StructuralBandShares, SinesPutTheirPowerInTheirBands) {
  // Powers a²/2: 0.5 at 800 Hz and 2 at 2500 Hz, nothing elsewhere: shares 0.2 and 0.8, at any
  // sample rate. A 60 Hz line lies below the bands and counts for nothing.
  for (double fs : {12000.0, 48000.0}) {
    const std::vector<double> x = Sines(fs, 2, {{800, 1}, {2500, 2}, {60, 5}});
    BandShares s;
    ASSERT_TRUE(StructuralBandShares(x.data(), x.size(), fs, &s).ok());
    EXPECT_NEAR(s[0], 0.2, 1e-3) << fs;
    EXPECT_NEAR(s[2], 0.8, 1e-3) << fs;
    EXPECT_NEAR(s[1] + s[3] + s[4], 0, 1e-3) << fs;
  }
}

TEST(StructuralBandShares, WhiteNoiseSharesFollowTheBandwidths) {
  // A flat spectrum: each band's share is its width over the 5 kHz covered.
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> x(size_t{12000} * 20);
  for (double& v : x) v = g(rng);
  BandShares s;
  ASSERT_TRUE(StructuralBandShares(x.data(), x.size(), 12000, &s).ok());
  const double widths[] = {500, 1000, 1000, 1000, 1500};
  for (int b = 0; b < kStructuralBandCount; ++b) EXPECT_NEAR(s[b], widths[b] / 5000, 0.01) << b;
}

TEST(StructuralBandShares, RejectsALowRateAShortSignalAndSilence) {
  const std::vector<double> x = Sines(12000, 1, {{1000, 1}});
  BandShares s;
  EXPECT_FALSE(StructuralBandShares(x.data(), x.size(), 8000, &s).ok());
  EXPECT_FALSE(StructuralBandShares(x.data(), 100, 12000, &s).ok());
  const std::vector<double> zero(12000, 0.0);
  EXPECT_FALSE(StructuralBandShares(zero.data(), zero.size(), 12000, &s).ok());
}

TEST(WelchPower, AveragesOverHalfOverlappingSegments) {
  // A sine on bin 8 of a 64-sample Hann segment: |X_8|² = (a N / 4)² in every segment.
  const size_t n = 64;
  std::vector<double> x(4 * n);
  for (size_t i = 0; i < x.size(); ++i) x[i] = 2 * std::sin(2 * M_PI * 8 * i / n);
  std::vector<double> psd;
  ASSERT_TRUE(WelchPower(x.data(), x.size(), n, 7, 9, &psd).ok());
  ASSERT_EQ(psd.size(), 3u);
  EXPECT_NEAR(psd[1], std::pow(2.0 * n / 4, 2), 1e-6);
  EXPECT_NEAR(psd[0], std::pow(2.0 * n / 8, 2), 1e-6);  // the Hann window's neighbours, −6 dB
  EXPECT_FALSE(WelchPower(x.data(), x.size(), 48, 0, 4, &psd).ok());  // not a power of two
  EXPECT_FALSE(WelchPower(x.data(), x.size(), n, 5, 40, &psd).ok());  // above Nyquist
  EXPECT_FALSE(WelchPower(x.data(), n - 1, n, 0, 4, &psd).ok());      // shorter than a segment
}

TEST(BandOverlap, SharedPowerOfTwoDistributions) {
  const BandShares a = {0.1, 0.2, 0.3, 0.4, 0.0};
  EXPECT_NEAR(BandOverlap(a, a), 1.0, 1e-12);
  // All in 1-2 kHz against all in 3-4 kHz: nothing alike.
  EXPECT_DOUBLE_EQ(BandOverlap({0, 1, 0, 0, 0}, {0, 0, 0, 1, 0}), 0);
  // min per band: 0.1 + 0.2 + 0.1 + 0 + 0.
  EXPECT_NEAR(BandOverlap(a, {0.5, 0.3, 0.1, 0.0, 0.1}), 0.4, 1e-12);
  EXPECT_TRUE(std::isnan(BandOverlap(a, NanBandShares())));
}

}  // namespace
}  // namespace bdx
