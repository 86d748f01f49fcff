#include "engine/dsp/tridiagonal.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bdx {
namespace {

// One Laguerre step at σ for p(σ) = det(T − σI) = Π d_k, the pivots
//   d_0 = a_0 − σ,  d_k = a_k − σ − b²_{k−1} / d_{k−1},
// with G = p′/p = Σ d′_k/d_k and H = G² − p″/p = Σ (d′_k/d_k)² − Σ d″_k/d_k from
//   d′_k = −1 + b²_{k−1} d′_{k−1}/d²_{k−1},
//   d″_k = b²_{k−1} (d″_{k−1}/d²_{k−1} − 2 d′²_{k−1}/d³_{k−1}).
// Returns the step (σ_next = σ − step); 0 when σ is a root.
double LaguerreStep(const double* diag, const double* subdiag, int n, double sigma) {
  // A pivot this small is a root of a leading submatrix; nudging it keeps the sums finite.
  constexpr double kTiny = 1e-290;
  double d = diag[0] - sigma, dp = -1.0, dpp = 0.0;
  double g = 0.0, s2 = 0.0, s3 = 0.0;
  for (int k = 0;; ++k) {
    if (std::fabs(d) < kTiny) d = std::copysign(kTiny, d);
    const double q = 1.0 / d;
    const double e = dp * q;  // d′_k / d_k
    g += e;
    s2 += e * e;
    s3 += dpp * q;
    if (k + 1 == n) break;
    const double b2 = subdiag[k] * subdiag[k];
    const double next_dpp = b2 * q * (dpp * q - 2.0 * e * e);
    dp = -1.0 + b2 * e * q;
    dpp = next_dpp;
    d = diag[k + 1] - sigma - b2 * q;
  }
  if (!std::isfinite(g)) return 0.0;  // |p| underflowed to a root
  const double h = s2 - s3;
  const double nd = static_cast<double>(n);
  const double root = std::sqrt(std::max(0.0, (nd - 1.0) * (nd * h - g * g)));
  const double denominator = std::fabs(g + root) >= std::fabs(g - root) ? g + root : g - root;
  if (denominator == 0.0) return 0.0;
  return nd / denominator;
}

// The root of p outermost on the side of `start` (outside the spectrum).
bool OutermostRoot(const double* diag, const double* subdiag, int n, double start, double scale,
                   double* root) {
  double sigma = start;
  for (int it = 0; it < 60; ++it) {
    const double step = LaguerreStep(diag, subdiag, n, sigma);
    if (!std::isfinite(step)) return false;
    sigma -= step;
    if (std::fabs(step) <= 4.0 * std::numeric_limits<double>::epsilon() * scale) {
      *root = sigma;
      return std::isfinite(sigma);
    }
  }
  return false;
}

}  // namespace

bool TridiagonalExtremeEigenvalues(const double* diag, const double* subdiag, int n, double* lo,
                                   double* hi) {
  if (n < 1) return false;
  // Gershgorin: every eigenvalue lies in ∪ [a_k − r_k, a_k + r_k].
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (int k = 0; k < n; ++k) {
    const double r =
        (k > 0 ? std::fabs(subdiag[k - 1]) : 0.0) + (k + 1 < n ? std::fabs(subdiag[k]) : 0.0);
    if (!std::isfinite(diag[k]) || !std::isfinite(r)) return false;
    low = std::min(low, diag[k] - r);
    high = std::max(high, diag[k] + r);
  }
  const double scale = std::max({std::fabs(low), std::fabs(high), 1e-300});
  // Start just outside the bounds, so that no pivot of the first step is zero.
  const double margin = 1e-3 * scale + 1e-300;
  return OutermostRoot(diag, subdiag, n, low - margin, scale, lo) &&
         OutermostRoot(diag, subdiag, n, high + margin, scale, hi);
}

}  // namespace bdx
