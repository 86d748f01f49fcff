#include "engine/dsp/tridiagonal.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <vector>

namespace bdx {
namespace {

// The extreme eigenvalues of Eigen's full symmetric QR, the independent reference.
void Reference(const std::vector<double>& diag, const std::vector<double>& sub, double* lo,
               double* hi) {
  const int n = static_cast<int>(diag.size());
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) t(k, k) = diag[k];
  for (int k = 0; k + 1 < n; ++k) t(k, k + 1) = t(k + 1, k) = sub[k];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(t, Eigen::EigenvaluesOnly);
  *lo = eig.eigenvalues()(0);
  *hi = eig.eigenvalues()(n - 1);
}

void ExpectMatchesReference(const std::vector<double>& diag, const std::vector<double>& sub) {
  double lo = 0, hi = 0, want_lo = 0, want_hi = 0;
  ASSERT_TRUE(TridiagonalExtremeEigenvalues(diag.data(), sub.data(), static_cast<int>(diag.size()),
                                            &lo, &hi));
  Reference(diag, sub, &want_lo, &want_hi);
  const double scale = std::max(std::fabs(want_lo), std::fabs(want_hi));
  EXPECT_NEAR(lo, want_lo, 1e-13 * scale) << "n " << diag.size();
  EXPECT_NEAR(hi, want_hi, 1e-13 * scale) << "n " << diag.size();
}

TEST(TridiagonalExtremeEigenvalues, MatchesFullQrOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {1, 2, 3, 8, 16, 32, 64, 128}) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> diag(n), sub(n > 1 ? n - 1 : 1);
      for (double& v : diag) v = u(rng);
      for (double& v : sub) v = u(rng);
      ExpectMatchesReference(diag, sub);
    }
  }
}

TEST(TridiagonalExtremeEigenvalues, KnownSpectrumOfTheSecondDifferenceMatrix) {
  // tridiag(−1, 2, −1): λ_k = 2 − 2 cos(kπ/(n+1)), k = 1 … n.
  const int n = 64;
  std::vector<double> diag(n, 2.0), sub(n - 1, -1.0);
  double lo = 0, hi = 0;
  ASSERT_TRUE(TridiagonalExtremeEigenvalues(diag.data(), sub.data(), n, &lo, &hi));
  EXPECT_NEAR(lo, 2.0 - 2.0 * std::cos(M_PI / (n + 1)), 1e-14);
  EXPECT_NEAR(hi, 2.0 - 2.0 * std::cos(n * M_PI / (n + 1)), 1e-13);
}

TEST(TridiagonalExtremeEigenvalues, SplitAndClusteredSpectra) {
  // A zero off-diagonal splits the matrix; equal diagonal blocks give a double eigenvalue.
  ExpectMatchesReference({1.0, 1.0, 1.0, 1.0}, {0.5, 0.0, 0.5});
  ExpectMatchesReference({3.0, -2.0, 0.5}, {0.0, 0.0});
  // Wilkinson's W21+: the largest pair agrees to ~1e-14.
  std::vector<double> diag(21), sub(20, 1.0);
  for (int k = 0; k < 21; ++k) diag[k] = std::abs(10 - k);
  ExpectMatchesReference(diag, sub);
}

TEST(TridiagonalExtremeEigenvalues, RejectsNonFiniteInput) {
  const double diag[2] = {1.0, NAN}, sub[1] = {0.5};
  double lo = 0, hi = 0;
  EXPECT_FALSE(TridiagonalExtremeEigenvalues(diag, sub, 2, &lo, &hi));
  EXPECT_FALSE(TridiagonalExtremeEigenvalues(diag, sub, 0, &lo, &hi));
}

}  // namespace
}  // namespace bdx
