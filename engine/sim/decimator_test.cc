#include "engine/sim/decimator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <vector>

namespace bdx {
namespace {

// |H(f)| of an FIR at f (relative to its input rate).
double Gain(const std::vector<double>& taps, double f) {
  std::complex<double> h = 0;
  for (size_t k = 0; k < taps.size(); ++k) h += taps[k] * std::polar(1.0, -2 * M_PI * f * k);
  return std::abs(h);
}

TEST(DecimationFilter, PassesTheBandAndRejectsEverythingThatWouldAlias) {
  DecimatorDesign d;
  d.factor = 25;
  std::vector<double> taps;
  ASSERT_TRUE(DesignDecimationFilter(d, &taps).ok());
  ASSERT_EQ(taps.size() % 2, 1u);
  for (double f = 0; f <= 0.4; f += 0.02) {
    EXPECT_NEAR(Gain(taps, f / d.factor), 1.0, 1e-3) << "pass band, f/fs_out = " << f;
  }
  for (double f = 0.5; f <= 12.5; f += 0.173) {
    EXPECT_LT(Gain(taps, f / d.factor), std::pow(10.0, -78.0 / 20)) << "stop band " << f;
  }
}

TEST(DecimationFilter, FactorOneIsIdentity) {
  DecimatorDesign d;
  std::vector<double> taps;
  ASSERT_TRUE(DesignDecimationFilter(d, &taps).ok());
  EXPECT_EQ(taps, std::vector<double>{1.0});
}

TEST(DecimationFilter, RejectsInvertedBandEdges) {
  DecimatorDesign d;
  d.factor = 4;
  d.pass_fraction = 0.5;
  d.stop_fraction = 0.4;
  std::vector<double> taps;
  const Status s = DesignDecimationFilter(d, &taps);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("pass_fraction"), std::string::npos);
}

// Streams x through a PolyphaseDecimator and checks every output against the direct sum
// Σ_j taps[j] x[k·factor + j], built in the same order: equal to the bit.
void ExpectStreamEqualsDirectConvolution(const std::vector<double>& taps, int factor) {
  std::vector<double> x(40 * taps.size() + 7 * static_cast<size_t>(factor));
  uint64_t state = 12345;
  for (double& v : x) {  // a reproducible pseudo-random signal in [-1, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    v = static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
  }
  const PolyphaseDecimator d(taps, factor);
  DecimatorStream stream(&d);
  for (int pass = 0; pass < 2; ++pass) {  // a Reset stream starts again from scratch
    stream.Reset();
    size_t k = 0;
    for (size_t n = 0; n < x.size(); ++n) {
      double y = 0;
      if (!stream.Feed(x[n], &y)) continue;
      ASSERT_EQ(n, k * factor + taps.size() - 1) << "output " << k << " came at the wrong input";
      double direct = 0;
      for (size_t j = 0; j < taps.size(); ++j) direct += taps[j] * x[k * factor + j];
      ASSERT_EQ(y, direct) << "output " << k << ", factor " << factor;
      ++k;
    }
    EXPECT_EQ(k, (x.size() - taps.size()) / factor + 1) << "every complete output came out";
  }
}

TEST(DecimatorStream, EqualsTheDirectConvolutionBitForBit) {
  DecimatorDesign design;
  design.factor = 18;  // the 12 kHz database rows
  std::vector<double> taps;
  ASSERT_TRUE(DesignDecimationFilter(design, &taps).ok());
  ExpectStreamEqualsDirectConvolution(taps, 18);
}

TEST(DecimatorStream, HandlesFiltersShorterThanTheFactorAndNoDecimation) {
  ExpectStreamEqualsDirectConvolution({0.25, 0.5, 0.25}, 7);  // one output in flight
  ExpectStreamEqualsDirectConvolution({1.0}, 1);              // the identity, every sample
  ExpectStreamEqualsDirectConvolution({0.1, 0.2, 0.3, 0.2, 0.1, 0.05, 0.05}, 3);
}

// A tone in the pass band comes out at its amplitude and, the filter's delay compensated, its
// phase: output k is the tone at input k·factor.
TEST(DecimateRecord, KeepsAPassBandToneInPlace) {
  const double fs_in = 48000, f = 1234.5;  // Hz; pass band edge 0.4 · 12 kHz = 4.8 kHz
  std::vector<double> x(48000), y;
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2 * M_PI * f * i / fs_in + 0.3);
  ASSERT_TRUE(DecimateRecord(x, DecimatorDesign{.factor = 4}, &y).ok());
  ASSERT_EQ(y.size(), 12000u);
  for (size_t k = 500; k + 500 < y.size(); k += 97)  // away from the zero-padded ends
    EXPECT_NEAR(y[k], std::sin(2 * M_PI * f * (4.0 * k) / fs_in + 0.3), 2e-3) << k;
}

// A tone that would alias (7 kHz onto 5 kHz at 12 kHz) is gone.
TEST(DecimateRecord, RemovesAToneThatWouldAlias) {
  std::vector<double> x(48001), y;
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2 * M_PI * 7000.0 * i / 48000);
  ASSERT_TRUE(DecimateRecord(x, DecimatorDesign{.factor = 4}, &y).ok());
  ASSERT_EQ(y.size(), 12001u) << "ceil(n / factor) outputs";
  double peak = 0;
  for (size_t k = 500; k + 500 < y.size(); ++k) peak = std::max(peak, std::fabs(y[k]));
  EXPECT_LT(peak, std::pow(10.0, -78.0 / 20));
}

TEST(DecimateRecord, RejectsAnInvalidDesign) {
  std::vector<double> y;
  EXPECT_FALSE(DecimateRecord({1, 2, 3}, DecimatorDesign{.factor = 0}, &y).ok());
}

}  // namespace
}  // namespace bdx
