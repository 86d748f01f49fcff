#include "engine/dsp/floor_level.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace bdx {
namespace {

std::vector<double> WhiteNoise(size_t n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

TEST(FloorLevel, ReadsWhiteNoiseAtItsChiSquareQuantile) {
  // 12-sample blocks of N(0, σ²): block mean square ~ σ² χ²₁₂ / 12, whose 20th percentile is
  // 7.8073 / 12 (SciPy: chi2.ppf(0.2, 12)), so the floor is 0.8066 σ.
  const std::vector<double> x = WhiteNoise(120000, 0.05, 3);
  double floor = 0;
  ASSERT_TRUE(FloorLevel(x.data(), x.size(), 12000, {}, &floor).ok());
  EXPECT_NEAR(floor, 0.8066 * 0.05, 0.01 * 0.05);
}

TEST(FloorLevel, SparseImpactsRaiseTheRmsButNotTheFloor) {
  // A burst every 6 ms (a BPFI-like train) decaying in 0.5 ms, 20x the noise: the RMS grows
  // several-fold, the floor by a few per cent; a floor twice as high reads twice as high.
  std::vector<double> x = WhiteNoise(120000, 0.05, 4);
  double floor0 = 0;
  ASSERT_TRUE(FloorLevel(x.data(), x.size(), 12000, {}, &floor0).ok());
  double rms0 = 0, rms1 = 0;
  for (double v : x) rms0 += v * v;
  for (size_t start = 0; start < x.size(); start += 72) {
    for (size_t i = 0; i < 24 && start + i < x.size(); ++i) {
      x[start + i] += 1.0 * std::exp(-static_cast<double>(i) / 6.0) * std::sin(1.6 * i);
    }
  }
  for (double v : x) rms1 += v * v;
  double floor1 = 0;
  ASSERT_TRUE(FloorLevel(x.data(), x.size(), 12000, {}, &floor1).ok());
  EXPECT_GT(std::sqrt(rms1 / rms0), 3.0);
  EXPECT_LT(floor1 / floor0, 1.1);
  for (double& v : x) v *= 2;
  double floor2 = 0;
  ASSERT_TRUE(FloorLevel(x.data(), x.size(), 12000, {}, &floor2).ok());
  EXPECT_NEAR(floor2, 2 * floor1, 1e-12);
}

TEST(FloorLevel, RejectsShortSignalsAndInvalidOptions) {
  const std::vector<double> x(100, 1.0);
  double floor = 0;
  EXPECT_EQ(FloorLevel(x.data(), x.size(), 12000, {}, &floor).code(),
            Status::Code::kInvalidArgument);  // 8 blocks of 12
  EXPECT_EQ(FloorLevel(x.data(), x.size(), 1000, {}, &floor).code(),
            Status::Code::kInvalidArgument);  // a 1-sample block
  FloorLevelOptions o;
  o.quantile = 1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("quantile"), std::string::npos);
  EXPECT_EQ(FloorLevel(x.data(), x.size(), 12000, o, &floor).code(),
            Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
