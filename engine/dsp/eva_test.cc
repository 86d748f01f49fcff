#include "engine/dsp/eva.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/dsp/stats.h"

namespace bdx {
namespace {

struct Blurred {
  std::vector<double> x;        // observed: impulses * resonance + noise
  std::vector<size_t> impulse;  // impulse instants, samples
};

// Impulses (random amplitude 0.7…1.3, period 97 ± 3 samples) through a decaying resonance
// h(n) = e^{−n/12} sin(2π·0.21 n), plus white noise at `noise` RMS.
Blurred MakeBlurred(size_t n, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> amp(0.7, 1.3);
  std::uniform_int_distribution<int> jitter(-3, 3);
  std::normal_distribution<double> gauss(0.0, noise);
  Blurred b;
  b.x.assign(n, 0.0);
  for (size_t t = 150; t + 200 < n; t += 97 + jitter(rng)) {
    b.impulse.push_back(t);
    const double a = amp(rng);
    for (size_t j = 0; j < 120; ++j)
      b.x[t + j] += a * std::exp(-static_cast<double>(j) / 12.0) * std::sin(2 * M_PI * 0.21 * j);
  }
  for (auto& v : b.x) v += gauss(rng);
  return b;
}

TEST(Eva, RecoversImpulseTimesAndRaisesKurtosis) {
  const size_t n = 12000;
  const Blurred b = MakeBlurred(n, 0.05, 1);
  EvaDeconvolver eva(n, 64);
  EvaOptions opts;
  std::vector<double> y(n);
  EvaResult result;
  const size_t m = eva.Run(b.x.data(), n, opts, y.data(), &result);
  ASSERT_EQ(m, n - 63);
  ASSERT_EQ(result.output_offset, 63u);
  const double k_in = Kurtosis(b.x.data(), n);
  EXPECT_GT(result.kurtosis, 3.0 * k_in) << "input " << k_in << ", L " << result.length;
  EXPECT_NEAR(Kurtosis(y.data(), m), result.kurtosis, 1e-9);

  // The filter delay is unknown (blind); find the lag at which the output's magnitude lines up
  // best with the impulse instants, then require that at nearly every impulse the output peak
  // of its neighbourhood sits at that lag (±1 sample).
  auto at = [&](long t) { return t >= 0 && t < static_cast<long>(m) ? std::fabs(y[t]) : 0.0; };
  long best_lag = 0;
  double best_sum = -1;
  for (long lag = -130; lag <= 130; ++lag) {
    double s = 0;
    for (size_t t : b.impulse) s += at(static_cast<long>(t) - 63 + lag);
    if (s > best_sum) {
      best_sum = s;
      best_lag = lag;
    }
  }
  int hits = 0;
  for (size_t t : b.impulse) {
    const long c = static_cast<long>(t) - 63 + best_lag;
    long arg = c;
    for (long u = c - 30; u <= c + 30; ++u)
      if (at(u) > at(arg)) arg = u;
    if (std::labs(arg - c) <= 1) ++hits;
  }
  EXPECT_GE(hits, static_cast<int>(0.95 * b.impulse.size()))
      << hits << " of " << b.impulse.size() << " impulses at lag " << best_lag;
}

TEST(Eva, ChoosesALengthAndConvergesOnCleanImpulses) {
  const size_t n = 8000;
  const Blurred b = MakeBlurred(n, 0.01, 2);
  EvaDeconvolver eva(n, 64);
  EvaOptions opts;
  std::vector<double> y(n);
  EvaResult result;
  eva.Run(b.x.data(), n, opts, y.data(), &result);
  EXPECT_GE(result.length, opts.min_length);
  EXPECT_LE(result.length, opts.max_length);
  EXPECT_GT(result.iterations, 0);
  // A near-perfect equalizer of this resonance turns the ringing into spikes: for impulses
  // every ~97 samples with amplitudes 0.7–1.3, kurtosis of a spike train is ≈ 97·E[a⁴]/E[a²]².
  EXPECT_GT(result.kurtosis, 30.0);
}

TEST(Eva, GaussianNoiseIsNotMadeImpulsive) {
  const size_t n = 12000;
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n), y(n);
  for (auto& v : x) v = g(rng);
  EvaDeconvolver eva(n, 64);
  EvaResult result;
  eva.Run(x.data(), n, EvaOptions(), y.data(), &result);
  // A filter of L taps fitted to one window can raise the sample kurtosis of noise only a
  // little (overfitting), nowhere near what real impulses give.
  EXPECT_LT(result.kurtosis, 4.0);
}

}  // namespace
}  // namespace bdx
