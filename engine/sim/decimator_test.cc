#include "engine/sim/decimator.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace bdx
