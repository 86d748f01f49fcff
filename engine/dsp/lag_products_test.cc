#include "engine/dsp/lag_products.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace bdx {
namespace {

class LagProductsSizes : public ::testing::TestWithParam<std::pair<int, size_t>> {};

// Every kernel against the plain triple loop, for lengths and sizes that hit all SIMD tails.
TEST_P(LagProductsSizes, MatchNaiveSums) {
  const auto [L, m] = GetParam();
  std::mt19937 rng(L * 1000 + static_cast<unsigned>(m));
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> xbuf(m + L), w(m), y(m);
  for (auto& v : xbuf) v = g(rng);
  for (auto& v : w) v = std::fabs(g(rng));
  for (auto& v : y) v = g(rng);
  const double* x = xbuf.data() + (L - 1);
  std::vector<float> xfbuf(xbuf.begin(), xbuf.end()), wf(w.begin(), w.end());
  const float* xf = xfbuf.data() + (L - 1);

  std::vector<double> d(L * L), df(L * L), u(std::max<size_t>(m, 1024));
  std::vector<float> uf(2064);
  WeightedLagProducts(x, w.data(), m, L, u.data(), d.data(), L);
  WeightedLagProductsFloat(xf, wf.data(), m, L, uf.data(), df.data(), L);
  for (int i = 0; i < L; ++i)
    for (int j = 0; j < L; ++j) {
      double ref = 0;
      for (size_t t = 0; t < m; ++t)
        ref += w[t] * x[static_cast<long>(t) - i] * x[static_cast<long>(t) - j];
      EXPECT_NEAR(d[i * L + j], ref, 1e-9 * m) << i << "," << j;
      EXPECT_NEAR(df[i * L + j], ref, 1e-5 * m) << i << "," << j;
    }

  std::vector<double> c(L), fir(m);
  for (auto& v : c) v = g(rng);
  FirFilter(x, m, c.data(), L, fir.data());
  for (size_t t = 0; t < m; ++t) {
    double ref = 0;
    for (int k = 0; k < L; ++k) ref += c[k] * x[static_cast<long>(t) - k];
    EXPECT_NEAR(fir[t], ref, 1e-12 * L * 10);
  }
  EXPECT_NEAR(
      Dot(y.data(), w.data(), m),
      [&] {
        double s = 0;
        for (size_t t = 0; t < m; ++t) s += y[t] * w[t];
        return s;
      }(),
      1e-9 * m);
}

INSTANTIATE_TEST_SUITE_P(Tails, LagProductsSizes,
                         ::testing::Values(std::make_pair(1, size_t{7}),
                                           std::make_pair(3, size_t{13}),
                                           std::make_pair(8, size_t{1000}),
                                           std::make_pair(13, size_t{1537}),
                                           std::make_pair(64, size_t{2051})));

}  // namespace
}  // namespace bdx
