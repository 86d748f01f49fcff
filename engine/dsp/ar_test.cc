#include "engine/dsp/ar.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <vector>

#include "engine/dsp/stats.h"

namespace bdx {
namespace {

// Coefficients a_1…a_4 of x(n) = Σ a_k x(n−k) + e(n) with poles 0.9·e^{±0.3πi}, 0.7·e^{±0.7πi}.
std::vector<double> Ar4Coefficients() {
  // (1 − 2 r cos θ z⁻¹ + r² z⁻²) for each pole pair, multiplied out.
  const double b1 = -2 * 0.9 * std::cos(0.3 * M_PI), b2 = 0.81;
  const double c1 = -2 * 0.7 * std::cos(0.7 * M_PI), c2 = 0.49;
  const double p[5] = {1.0, b1 + c1, b2 + c2 + b1 * c1, b1 * c2 + b2 * c1, b2 * c2};
  return {-p[1], -p[2], -p[3], -p[4]};
}

std::vector<double> SimulateAr(const std::vector<double>& a, size_t n, std::vector<double>* e,
                               unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const size_t warm = 1000;
  std::vector<double> x(n + warm, 0.0), innov(n + warm);
  for (size_t i = 0; i < n + warm; ++i) {
    innov[i] = noise(rng);
    double v = innov[i];
    for (size_t k = 1; k <= a.size(); ++k)
      if (i >= k) v += a[k - 1] * x[i - k];
    x[i] = v;
  }
  if (e) e->assign(innov.begin() + warm, innov.end());
  return std::vector<double>(x.begin() + warm, x.end());
}

TEST(ArModel, LevinsonMatchesDirectToeplitzSolve) {
  // r(k) of an arbitrary positive-definite Toeplitz matrix.
  const int p = 6;
  const double r[p + 1] = {2.0, 1.2, 0.5, 0.1, -0.2, -0.1, 0.05};
  std::vector<double> table(static_cast<size_t>(p + 1) * (p + 1)), sigma2(p + 1);
  ASSERT_EQ(LevinsonDurbin(r, p, table.data(), sigma2.data()), p);
  Eigen::MatrixXd R(p, p);
  Eigen::VectorXd rhs(p);
  for (int i = 0; i < p; ++i) {
    rhs(i) = r[i + 1];
    for (int j = 0; j < p; ++j) R(i, j) = r[std::abs(i - j)];
  }
  const Eigen::VectorXd a = R.ldlt().solve(rhs);
  for (int k = 1; k <= p; ++k) EXPECT_NEAR(table[p * (p + 1) + k], a(k - 1), 1e-12);
  EXPECT_NEAR(sigma2[p], r[0] - rhs.dot(a), 1e-12);
}

TEST(ArModel, RecoversAr4Coefficients) {
  const auto truth = Ar4Coefficients();
  const size_t n = 100000;
  const auto x = SimulateAr(truth, n, nullptr, 7);
  ArModel model(n, 30);
  ArOptions fixed;
  fixed.min_order = 4;
  fixed.max_order = 4;
  fixed.criterion = ArCriterion::kAic;
  model.Fit(x.data(), n, fixed);
  ASSERT_EQ(model.order(), 4);
  // Yule–Walker standard error ~ 1/√N ≈ 0.003 per coefficient; 0.02 is > 5σ.
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(model.coefficients()[k], truth[k], 0.02) << "a" << k + 1;
  EXPECT_NEAR(model.noise_variance(4), 1.0, 0.03);
}

TEST(ArModel, AicSelectsTheTrueOrderOfAnAr4Process) {
  const auto x = SimulateAr(Ar4Coefficients(), 50000, nullptr, 11);
  ArModel model(x.size(), 30);
  ArOptions aic;
  aic.min_order = 1;
  aic.max_order = 30;
  aic.criterion = ArCriterion::kAic;
  model.Fit(x.data(), x.size(), aic);
  // AIC is not consistent (may overfit by a few), but must never underfit a clear AR(4).
  EXPECT_GE(model.order(), 4);
  EXPECT_LE(model.order(), 8);
}

TEST(ArModel, ResidualOfTrueModelIsTheInnovation) {
  std::vector<double> innov;
  const auto x = SimulateAr(Ar4Coefficients(), 40000, &innov, 3);
  ArModel model(x.size(), 10);
  ArOptions fixed;
  fixed.min_order = fixed.max_order = 4;
  fixed.criterion = ArCriterion::kAic;
  model.Fit(x.data(), x.size(), fixed);
  std::vector<double> e(x.size());
  const size_t len = model.Residual(x.data(), x.size(), e.data());
  ASSERT_EQ(len, x.size() - 4);
  double se = 0, si = 0, sei = 0;
  for (size_t i = 0; i < len; ++i) {
    se += e[i] * e[i];
    si += innov[i + 4] * innov[i + 4];
    sei += e[i] * innov[i + 4];
  }
  EXPECT_GT(sei / std::sqrt(se * si), 0.999);
}

TEST(ArModel, ResidualKurtosisRisesAboveInputOnSinePlusImpulses) {
  const double fs = 12000;
  const size_t n = 12000;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) {
    const double t = i / fs;
    x[i] = std::sin(2 * M_PI * 29.7 * t) + 0.5 * std::sin(2 * M_PI * 297 * t + 1.0) + noise(rng);
  }
  // Impacts every 111 samples, each a short decaying ring at 2.5 kHz.
  for (size_t s = 50; s < n; s += 111)
    for (size_t j = 0; j < 40 && s + j < n; ++j)
      x[s + j] +=
          0.6 * std::exp(-static_cast<double>(j) / 6.0) * std::sin(2 * M_PI * 2500 * j / fs);
  const double k_in = Kurtosis(x.data(), n);
  ArModel model(n, 60);
  ArOptions opts;  // residual-kurtosis criterion, orders 4…60
  model.Fit(x.data(), n, opts);
  std::vector<double> e(n);
  const size_t len = model.Residual(x.data(), n, e.data());
  const double k_res = Kurtosis(e.data(), len);
  EXPECT_LT(k_in, 3.0);  // the sines dominate the input
  EXPECT_GT(k_res, k_in + 3.0) << "order " << model.order();
  EXPECT_NEAR(model.criterion_value(), k_res, 1e-9);
}

// A window with no impacts: coloured Gaussian noise, whose residual kurtosis is 3 within the
// estimate's noise at every order. The plain maximum picks the order by that noise, so copies of
// one window that differ by a little added noise (another recorder) get different orders; the
// one-standard-error rule gives both the smallest order.
TEST(ArModel, KurtosisFlatOverTheOrdersGivesTheSmallestOrderWhateverTheNoise) {
  const size_t n = 12000;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n, 0.0);
  for (size_t i = 2; i < n; ++i) x[i] = 1.6 * x[i - 1] - 0.8 * x[i - 2] + g(rng);
  ArOptions plain;
  plain.kurtosis_tolerance_se = 0;
  const ArOptions one_se;  // the default
  ArModel model(n, one_se.max_order);
  std::vector<int> plain_orders;
  for (int copy = 0; copy < 6; ++copy) {
    std::vector<double> y = x;
    for (double& v : y) v += 0.02 * g(rng);  // ≈ 1 % of the RMS, as a recorder's own noise
    model.Fit(y.data(), n, plain);
    plain_orders.push_back(model.order());
    model.Fit(y.data(), n, one_se);
    EXPECT_EQ(model.order(), one_se.min_order) << "copy " << copy;
    EXPECT_NEAR(model.criterion_value(), 3.0, 3 * std::sqrt(24.0 / n));
  }
  std::sort(plain_orders.begin(), plain_orders.end());
  EXPECT_GT(std::unique(plain_orders.begin(), plain_orders.end()) - plain_orders.begin(), 1)
      << "the plain maximum was stable here: the test no longer shows what the rule is for";
}

TEST(ArOptions, RejectsANegativeKurtosisTolerance) {
  ArOptions o;
  o.kurtosis_tolerance_se = -1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("kurtosis_tolerance_se"), std::string::npos) << error;
}

}  // namespace
}  // namespace bdx
