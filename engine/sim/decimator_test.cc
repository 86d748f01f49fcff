#include "engine/sim/decimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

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

}  // namespace
}  // namespace bdx
