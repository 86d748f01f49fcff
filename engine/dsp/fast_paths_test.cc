// The optimised kernels of the chain against straightforward computations of the same
// arithmetic. Tolerances: 0 where the optimised code performs the same operations in the same
// order (FIR blocking, the 4-lag correlation, the AVX-512 lag products against the 8-lane
// ones); 1e-13 relative where only the order of double sums of float-valued terms differs; 1e-12
// relative for sums re-associated across lanes (kurtosis) and for the lattice AR scan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/dsp/ar.h"
#include "engine/dsp/lag_products.h"
#include "engine/dsp/lag_products_avx512.h"
#include "engine/dsp/stats.h"

namespace bdx {
namespace {

struct Signals {
  std::vector<double> xbuf, w, y;
  std::vector<float> xfbuf, wf;
  const double* x = nullptr;
  const float* xf = nullptr;
};

// x readable from x[−(L−1)]; w ≥ 0 with occasional large values (impacts, as y² in EVA).
Signals MakeSignals(int L, size_t m, unsigned seed) {
  Signals s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  s.xbuf.resize(m + L);
  for (auto& v : s.xbuf) v = g(rng);
  s.w.resize(m);
  s.y.resize(m);
  for (size_t t = 0; t < m; ++t) {
    const double z = g(rng) * (t % 97 == 0 ? 30.0 : 1.0);
    s.w[t] = z * z;
    s.y[t] = g(rng);
  }
  s.x = s.xbuf.data() + (L - 1);
  s.xfbuf.assign(s.xbuf.begin(), s.xbuf.end());
  s.wf.assign(s.w.begin(), s.w.end());
  s.xf = s.xfbuf.data() + (L - 1);
  return s;
}

const std::pair<int, size_t> kSizes[] = {{1, 7},    {3, 13},    {8, 1000},  {13, 1537},
                                         {16, 256}, {32, 4099}, {64, 11937}};

// The float kernel's defined arithmetic, one entry at a time: in each 256-sample block, lane l
// sums u(t)·x(t − j) for t ≡ l (mod 8) by fused multiply-adds in float, u(t) = w(t)·x(t − i)
// rounded to float; the lane sums and the products of the < 8 trailing samples are added in
// double.
double FloatKernelEntry(const float* x, const float* w, size_t m, int i, int j) {
  double total = 0.0;
  for (size_t t0 = 0; t0 < m; t0 += 256) {
    const size_t bl = std::min<size_t>(256, m - t0), bl8 = bl & ~size_t{7};
    double block = 0.0;
    for (size_t l = 0; l < 8 && l < bl8; ++l) {
      float acc = 0.0f;
      for (size_t t = t0 + l; t < t0 + bl8; t += 8) {
        const float u = w[t] * x[static_cast<ptrdiff_t>(t) - i];
        acc = std::fma(u, x[static_cast<ptrdiff_t>(t) - j], acc);
      }
      block += acc;
    }
    for (size_t t = t0 + bl8; t < t0 + bl; ++t)
      block += static_cast<double>(w[t] * x[static_cast<ptrdiff_t>(t) - i]) *
               x[static_cast<ptrdiff_t>(t) - j];
    total += block;
  }
  return total;
}

TEST(FastPaths, FloatLagProductsFollowTheirDefinedArithmetic) {
  for (const auto& [L, m] : kSizes) {
    const Signals s = MakeSignals(L, m, 7 * L + static_cast<unsigned>(m));
    std::vector<double> d(static_cast<size_t>(L) * L), d8(static_cast<size_t>(L) * L);
    std::vector<float> u(2064);
    WeightedLagProductsFloat(s.xf, s.wf.data(), m, L, u.data(), d.data(), L);
    internal::WeightedLagProductsFloat8(s.xf, s.wf.data(), m, L, u.data(), d8.data(), L);
    double scale = 0.0;
    for (double v : d) scale = std::max(scale, std::fabs(v));
    for (int i = 0; i < L; ++i)
      for (int j = i; j < L; ++j) {
        const double ref = FloatKernelEntry(s.xf, s.wf.data(), m, i, j);
        EXPECT_NEAR(d[i * L + j], ref, 1e-13 * scale)
            << "L=" << L << " m=" << m << " " << i << "," << j;
        EXPECT_EQ(d[j * L + i], d[i * L + j]);
        EXPECT_NEAR(d8[i * L + j], ref, 1e-13 * scale);
      }
  }
}

TEST(FastPaths, Avx512LagProductsEqualThe8LaneKernel) {
  if (!internal::HaveAvx512LagProducts()) GTEST_SKIP() << "no AVX-512 on this CPU";
  for (const auto& [L, m] : kSizes) {
    const Signals s = MakeSignals(L, m, 11 * L + static_cast<unsigned>(m));
    std::vector<double> a(static_cast<size_t>(L) * L), b(static_cast<size_t>(L) * L);
    std::vector<float> u(2064);
    internal::WeightedLagProductsFloat8(s.xf, s.wf.data(), m, L, u.data(), a.data(), L);
    internal::WeightedLagProductsFloatAvx512(s.xf, s.wf.data(), m, L, u.data() + 3, b.data(), L);
    for (int k = 0; k < L * L; ++k) EXPECT_EQ(a[k], b[k]) << "L=" << L << " m=" << m << " " << k;
  }
}

TEST(FastPaths, FirFilterIsTheTapByTapSum) {
  for (const auto& [L, m] : kSizes) {
    const Signals s = MakeSignals(L, m, 3 * L + static_cast<unsigned>(m));
    std::vector<double> c(L), y(m);
    std::mt19937 rng(L);
    std::normal_distribution<double> g(0.0, 1.0);
    for (auto& v : c) v = g(rng);
    FirFilter(s.x, m, c.data(), L, y.data());
    for (size_t t = 0; t < m; ++t) {
      // c_0·x[t], then + c_k·x[t − k] for k = 1 … L−1 (fused where the CPU fuses).
      double ref = c[0] * s.x[t], mag = std::fabs(ref);
      for (int k = 1; k < L; ++k) {
        ref = std::fma(c[k], s.x[static_cast<ptrdiff_t>(t) - k], ref);
        mag += std::fabs(c[k] * s.x[static_cast<ptrdiff_t>(t) - k]);
      }
      ASSERT_NEAR(y[t], ref, 1e-15 * L * mag) << "L=" << L << " t=" << t;
    }
  }
}

TEST(FastPaths, FirFilterWithSquaresIsTheFilterItsSquaresAndTheirSums) {
  for (const auto& [L, m] : kSizes) {
    const Signals s = MakeSignals(L, m, 13 * L + static_cast<unsigned>(m));
    std::vector<double> c(L), y(m), plain(m), sums(4);
    for (int k = 0; k < L; ++k) c[k] = std::sin(0.7 * k + 0.3);
    std::vector<float> wf(m);
    FirFilterWithSquares(s.x, m, c.data(), L, y.data(), wf.data(), sums.data());
    FirFilter(s.x, m, c.data(), L, plain.data());
    long double ref[4] = {0, 0, 0, 0};
    for (size_t t = 0; t < m; ++t) {
      ASSERT_EQ(y[t], plain[t]) << "L=" << L << " t=" << t;
      volatile double w = y[t] * y[t];  // volatile: the square rounded to double
      ASSERT_EQ(wf[t], static_cast<float>(w)) << t;
      long double p = y[t];
      for (int k = 0; k < 4; ++k, p *= y[t]) ref[k] += p;
    }
    long double abs_ref[4] = {0, 0, 0, 0};  // Σ|y|^k bounds the rounding of the sums
    for (size_t t = 0; t < m; ++t)
      for (int k = 0; k < 4; ++k) abs_ref[k] += std::pow(std::fabs(y[t]), k + 1);
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(sums[k], static_cast<double>(ref[k]), 1e-13 * static_cast<double>(abs_ref[k]))
          << "L=" << L << " m=" << m << " moment " << k + 1;
  }
}

TEST(FastPaths, KurtosisFromRawSumsIsTheTwoPassKurtosis) {
  const Signals s = MakeSignals(1, 12000, 99);
  std::vector<double> x(s.w.begin(), s.w.end());
  for (double offset : {0.0, 0.1}) {  // |mean| ≪ std, as for a filtered signal
    double sums[4] = {0, 0, 0, 0};
    for (double& v : x) v += offset;
    for (double v : x) {
      sums[0] += v;
      sums[1] += v * v;
      sums[2] += v * v * v;
      sums[3] += v * v * v * v;
    }
    const double two_pass = Kurtosis(x.data(), x.size());
    EXPECT_NEAR(KurtosisFromRawSums(sums, x.size()), two_pass, 1e-12 * two_pass) << offset;
  }
  const double constant[4] = {5.0, 5.0, 5.0, 5.0};
  EXPECT_EQ(KurtosisFromRawSums(constant, 5), 0.0);
  EXPECT_EQ(KurtosisFromRawSums(constant, 1), 0.0);
}

TEST(FastPaths, KurtosisMatchesALongDoubleTwoPass) {
  for (size_t n : {size_t{2}, size_t{15}, size_t{17}, size_t{1000}, size_t{120000}}) {
    const Signals s = MakeSignals(1, n, static_cast<unsigned>(n));
    long double mu = 0;
    for (size_t i = 0; i < n; ++i) mu += s.w[i];
    mu /= n;
    long double m2 = 0, m4 = 0;
    for (size_t i = 0; i < n; ++i) {
      const long double d = s.w[i] - mu;
      m2 += d * d;
      m4 += d * d * d * d;
    }
    const double ref = static_cast<double>((m4 / n) / ((m2 / n) * (m2 / n)));
    EXPECT_NEAR(Kurtosis(s.w.data(), n), ref, 1e-12 * ref) << n;
  }
}

// A sine, an AR(2) colouring and impacts: the residual kurtosis varies with the order.
std::vector<double> ArTestSignal(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.1);
  std::vector<double> x(n, 0.0);
  for (size_t i = 2; i < n; ++i)
    x[i] = 1.6 * x[i - 1] - 0.8 * x[i - 2] + g(rng) + 0.5 * std::sin(0.031 * i);
  for (size_t s = 40; s < n; s += 113)
    for (size_t j = 0; j < 30 && s + j < n; ++j) x[s + j] += std::exp(-0.2 * j) * std::sin(1.3 * j);
  return x;
}

TEST(FastPaths, ArResidualIsThePlainWhiteningLoop) {
  const size_t n = 12000;
  const std::vector<double> x = ArTestSignal(n, 1);
  ArModel model(n, 60);
  model.Fit(x.data(), n, ArOptions());
  std::vector<double> e(n);
  const size_t len = model.Residual(x.data(), n, e.data());
  const int p = model.order();
  const double* a = model.coefficients();
  double mean = 0;
  for (double v : x) mean += v;
  mean /= n;
  ASSERT_EQ(len, n - p);
  for (size_t i = 0; i < len; ++i) {
    double ref = x[i + p] - mean, mag = std::fabs(ref);
    for (int k = 1; k <= p; ++k) {
      ref -= a[k - 1] * (x[i + p - k] - mean);
      mag += std::fabs(a[k - 1] * (x[i + p - k] - mean));
    }
    ASSERT_NEAR(e[i], ref, 1e-14 * mag) << i;
  }
}

TEST(FastPaths, LatticeOrderScanChoosesWhatTheDirectFormScanChooses) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const size_t n = 12000;
    const std::vector<double> x = ArTestSignal(n, seed);
    // Direct form: Levinson on the biased autocorrelation, each order's residual by its
    // prediction-error filter.
    const ArOptions defaults;
    double mean = 0;
    for (double v : x) mean += v;
    mean /= n;
    std::vector<double> xc(n), r(defaults.max_order + 1, 0.0);
    for (size_t i = 0; i < n; ++i) xc[i] = x[i] - mean;
    for (int k = 0; k <= defaults.max_order; ++k) {
      long double acc = 0;
      for (size_t i = 0; i + k < n; ++i) acc += xc[i] * xc[i + k];
      r[k] = static_cast<double>(acc / n);
    }
    const int stride = defaults.max_order + 1;
    std::vector<double> table(static_cast<size_t>(stride) * stride), sigma2(stride);
    ASSERT_EQ(LevinsonDurbin(r.data(), defaults.max_order, table.data(), sigma2.data()),
              defaults.max_order);
    std::vector<double> kurtosis(stride, 0.0);
    for (int p = defaults.min_order; p <= defaults.max_order; ++p) {
      std::vector<double> e(n - p);
      for (size_t i = p; i < n; ++i) {
        double v = xc[i];
        for (int k = 1; k <= p; ++k) v -= table[p * stride + k] * xc[i - k];
        e[i - p] = v;
      }
      kurtosis[p] = Kurtosis(e.data(), e.size());
    }

    // The default rule: the smallest order within one standard error of the best of all.
    {
      ArModel model(n, defaults.max_order);
      model.Fit(x.data(), n, defaults);
      const double best = *std::max_element(kurtosis.begin() + defaults.min_order, kurtosis.end());
      int want = defaults.min_order;
      while (kurtosis[want] < best - std::sqrt(24.0 / n)) ++want;
      EXPECT_EQ(model.order(), want) << "seed " << seed;
      EXPECT_NEAR(model.criterion_value(), kurtosis[want], 1e-9 * best) << "seed " << seed;
    }
    // kurtosis_tolerance_se 0: the plain maximum over the coarse-then-fine scan.
    {
      ArOptions o;
      o.kurtosis_tolerance_se = 0;
      ArModel model(n, o.max_order);
      model.Fit(x.data(), n, o);
      double best = -1;
      int best_p = o.min_order;
      auto consider = [&](int p) {
        if (kurtosis[p] > best) best = kurtosis[p], best_p = p;
      };
      for (int p = o.min_order; p <= o.max_order; p += o.coarse_step) consider(p);
      const int centre = best_p;
      for (int p = std::max(o.min_order, centre - o.coarse_step + 1);
           p <= std::min(o.max_order, centre + o.coarse_step - 1); ++p)
        if (p != centre) consider(p);
      EXPECT_EQ(model.order(), best_p) << "seed " << seed;
      EXPECT_NEAR(model.criterion_value(), best, 1e-9 * best) << "seed " << seed;
    }
  }
}

}  // namespace
}  // namespace bdx
