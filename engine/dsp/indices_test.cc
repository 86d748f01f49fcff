#include "engine/dsp/indices.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "engine/dsp/resampler.h"

namespace bdx {
namespace {

// Independent moments of a list of line values: (skewness, kurtosis).
std::pair<double, double> LineMoments(const std::vector<double>& s) {
  double mean = 0;
  for (double v : s) mean += v;
  mean /= s.size();
  double m2 = 0, m3 = 0, m4 = 0;
  for (double v : s) {
    m2 += std::pow(v - mean, 2);
    m3 += std::pow(v - mean, 3);
    m4 += std::pow(v - mean, 4);
  }
  m2 /= s.size();
  m3 /= s.size();
  m4 /= s.size();
  return {m3 / std::pow(m2, 1.5), m4 / (m2 * m2)};
}

TEST(Indices, SineHasClosedFormValues) {
  const int seg = 1024, k0 = 100;
  const double fs = 12000, f = k0 * fs / seg;  // a bin-centred tone
  std::vector<double> x(12000);
  for (size_t i = 0; i < x.size(); ++i) x[i] = 2.5 * std::sin(2 * M_PI * f * i / fs + 0.2);
  IndexCalculator calc(seg);
  const Indices ix = calc.Compute(x.data(), x.size());
  // max|x| / mean|x| = A / (2A/π).
  EXPECT_NEAR(ix.impulse_factor, M_PI / 2, 2e-3);
  // mean √|A sin| = √A · (1/π)∫₀^π √sin θ dθ = √A · Γ(3/4) / (√π Γ(5/4)).
  const double mean_sqrt = std::tgamma(0.75) / (std::sqrt(M_PI) * std::tgamma(1.25));
  EXPECT_NEAR(ix.margin_factor, 1.0 / (mean_sqrt * mean_sqrt), 2e-3);
  // Hann: lines k0−1, k0, k0+1 in the ratio ½ : 1 : ½, all others zero.
  const int K = seg / 2;
  EXPECT_NEAR(ix.mean_frequency, static_cast<double>(k0) / K, 1e-9);
  EXPECT_NEAR(ix.rms_ratio, std::sqrt(k0 * k0 + 0.5) / k0, 1e-9);
  std::vector<double> lines(K, 0.0);
  lines[k0 - 2] = 0.5;  // lines[k−1] holds line k
  lines[k0 - 1] = 1.0;
  lines[k0] = 0.5;
  const auto [skew, kurt] = LineMoments(lines);
  EXPECT_NEAR(ix.spectral_skewness, skew, 1e-6 * skew);
  EXPECT_NEAR(ix.spectral_kurtosis, kurt, 1e-6 * kurt);
}

TEST(Indices, WhiteNoiseStaysWithinItsBounds) {
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(120000);
  for (auto& v : x) v = g(rng);
  const Indices ix = IndexCalculator(1024).Compute(x.data(), x.size());
  // Flat spectrum on lines k/K, k = 1…K: centroid (K+1)/(2K), RMS ratio → √(4/3).
  EXPECT_NEAR(ix.mean_frequency, 0.5, 0.01);
  EXPECT_NEAR(ix.rms_ratio, std::sqrt(4.0 / 3.0), 0.01);
  // Averaged over ~230 segments the line values are nearly Gaussian around a constant.
  EXPECT_LT(std::fabs(ix.spectral_skewness), 0.5);
  EXPECT_GT(ix.spectral_kurtosis, 2.0);
  EXPECT_LT(ix.spectral_kurtosis, 4.5);
  // Peak of 120 000 Gaussian samples ≈ 4.2–5σ; mean|x| = σ√(2/π); (mean √|x|)² ≈ 0.6760σ.
  EXPECT_GT(ix.impulse_factor, 4.0 / std::sqrt(2 / M_PI));
  EXPECT_LT(ix.impulse_factor, 5.5 / std::sqrt(2 / M_PI));
  EXPECT_GT(ix.margin_factor, 4.0 / 0.676);
  EXPECT_LT(ix.margin_factor, 5.5 / 0.676);
}

// Gaussian-windowed 2.7 kHz bursts every 1/107 s (an outer-race-like signal) over two tones;
// the bursts' spectrum (σ_f ≈ 200 Hz) is far below 5 kHz, so sampling at 12 kHz or 48 kHz
// describes the same band-limited signal.
std::vector<double> Impacts(double fs, double duration) {
  const size_t n = static_cast<size_t>(fs * duration);
  std::vector<double> x(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const double t = i / fs;
    x[i] = 0.3 * std::sin(2 * M_PI * 29.95 * t) + 0.1 * std::sin(2 * M_PI * 1234.5 * t);
    const int k = static_cast<int>(std::lround((t - 0.004) * 107.0));  // nearest burst
    const double dt = t - (0.004 + k / 107.0);
    x[i] += std::exp(-0.5 * std::pow(dt / 0.0008, 2)) * std::sin(2 * M_PI * 2700 * dt);
  }
  return x;
}

TEST(Indices, AmplitudeScaleDoesNotChangeThem) {
  auto x = Impacts(12000, 1.0);
  IndexCalculator calc(1024);
  const auto a = calc.Compute(x.data(), x.size()).AsArray();
  for (auto& v : x) v *= 1000.0;
  const auto b = calc.Compute(x.data(), x.size()).AsArray();
  for (int i = 0; i < Indices::kCount; ++i) EXPECT_NEAR(a[i], b[i], 1e-9 * std::fabs(a[i])) << i;
}

TEST(Indices, DoNotDependOnTheRecordingRateAfterResampling) {
  const auto native = Impacts(12000, 1.0);
  const auto fast = Impacts(48000, 1.0);
  std::vector<double> resampled(Resampler::OutputLength(fast.size(), 48000, 12000));
  Resampler().Resample(fast.data(), fast.size(), 48000, 12000, resampled.data());
  IndexCalculator calc(1024);
  // Compare the interiors (the resampler fades the first and last ~30 samples).
  const size_t skip = 64, len = 12000 - 2 * skip;
  const auto a = calc.Compute(native.data() + skip, len).AsArray();
  const auto b = calc.Compute(resampled.data() + skip, len).AsArray();
  // Same band-limited signal: only the resampler's ~1e-4 passband error separates them.
  for (int i = 0; i < Indices::kCount; ++i) EXPECT_NEAR(a[i], b[i], 2e-3 * std::fabs(a[i])) << i;
}

TEST(Indices, WindowDurationChangesFrequencyIndicesLittle) {
  const auto x = Impacts(12000, 4.0);
  IndexCalculator calc(1024);
  const Indices one = calc.Compute(x.data(), 12000);
  const Indices four = calc.Compute(x.data(), 48000);
  EXPECT_NEAR(one.mean_frequency, four.mean_frequency, 0.02 * four.mean_frequency);
  EXPECT_NEAR(one.rms_ratio, four.rms_ratio, 0.02 * four.rms_ratio);
}

}  // namespace
}  // namespace bdx
