#include "engine/dsp/stats.h"

#include <cmath>

namespace bdx {

double Mean(const double* x, size_t n) {
  if (n == 0) return 0.0;
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += x[i];
  return s / static_cast<double>(n);
}

double StandardDeviation(const double* x, size_t n) {
  if (n == 0) return 0.0;
  const double mu = Mean(x, n);
  double ss = 0.0;
  for (size_t i = 0; i < n; ++i) ss += (x[i] - mu) * (x[i] - mu);
  return std::sqrt(ss / static_cast<double>(n));
}

double Kurtosis(const double* x, size_t n) {
  if (n < 2) return 0.0;
  const double mu = Mean(x, n);
  double m2 = 0.0, m4 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double d = x[i] - mu;
    const double d2 = d * d;
    m2 += d2;
    m4 += d2 * d2;
  }
  if (m2 <= 0.0) return 0.0;
  m2 /= static_cast<double>(n);
  m4 /= static_cast<double>(n);
  return m4 / (m2 * m2);
}

double RemoveMean(double* x, size_t n) {
  const double mu = Mean(x, n);
  for (size_t i = 0; i < n; ++i) x[i] -= mu;
  return mu;
}

}  // namespace bdx
