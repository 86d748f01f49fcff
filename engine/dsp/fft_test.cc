#include "engine/dsp/fft.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace bdx {
namespace {

TEST(Fft, RealForwardMatchesNaiveDftAndInverseRoundTrips) {
  const size_t n = 64;
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  AlignedVector<double> x(n), back(n);
  for (auto& v : x) v = g(rng);
  AlignedVector<Complex> X(n / 2 + 1);
  const RealFft fft(n);
  fft.Forward(x.data(), X.data());
  for (size_t k = 0; k <= n / 2; ++k) {
    Complex ref = 0;
    for (size_t t = 0; t < n; ++t) ref += x[t] * std::polar(1.0, -2 * M_PI * k * t / n);
    EXPECT_NEAR(std::abs(X[k] - ref), 0.0, 1e-10) << k;
  }
  fft.Inverse(X.data(), back.data());
  for (size_t t = 0; t < n; ++t) EXPECT_NEAR(back[t] / n, x[t], 1e-12);
}

TEST(Fft, ComplexInverseUndoesForward) {
  const size_t n = 128;
  AlignedVector<Complex> x(n), X(n), back(n);
  for (size_t t = 0; t < n; ++t) x[t] = Complex(std::sin(0.3 * t), std::cos(0.11 * t * t));
  const ComplexFft fft(n);
  fft.Forward(x.data(), X.data());
  fft.Inverse(X.data(), back.data());
  for (size_t t = 0; t < n; ++t) EXPECT_NEAR(std::abs(back[t] / double(n) - x[t]), 0.0, 1e-12);
  // A pure tone lands in one bin.
  for (size_t t = 0; t < n; ++t) x[t] = std::polar(1.0, 2 * M_PI * 5 * t / n);
  fft.Forward(x.data(), X.data());
  EXPECT_NEAR(std::abs(X[5]), double(n), 1e-9);
  EXPECT_NEAR(std::abs(X[6]), 0.0, 1e-9);
}

TEST(Fft, NextPowerOfTwo) {
  EXPECT_EQ(NextPowerOfTwo(1), 1u);
  EXPECT_EQ(NextPowerOfTwo(12000), 16384u);
  EXPECT_EQ(NextPowerOfTwo(16384), 16384u);
}

}  // namespace
}  // namespace bdx
