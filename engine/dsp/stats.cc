#include "engine/dsp/stats.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "engine/dsp/simd.h"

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

using simd::Load;
using simd::Sum;
using simd::V8;

// Sums in 16 interleaved lanes (two 8-lane accumulators), so the passes run at vector speed
// instead of one dependent add per sample; the result differs from a sequential sum only in
// the last bits. Used for decisions (AR order, EVA stopping) and the reported kurtosis; the
// signal path uses Mean/RemoveMean above, which are left sequential so that the enhanced
// signal does not depend on this blocking.
BDX_MULTIVERSION
double Kurtosis(const double* x, size_t n) {
  if (n < 2) return 0.0;
  V8 s0 = {0}, s1 = {0};
  size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    s0 += Load(x + i);
    s1 += Load(x + i + 8);
  }
  double sum = Sum(s0 + s1);
  for (; i < n; ++i) sum += x[i];
  const double mu = sum / static_cast<double>(n);
  V8 a2 = {0}, b2 = {0}, a4 = {0}, b4 = {0};
  i = 0;
  for (; i + 16 <= n; i += 16) {
    const V8 d0 = Load(x + i) - mu, d1 = Load(x + i + 8) - mu;
    const V8 e0 = d0 * d0, e1 = d1 * d1;
    a2 += e0;
    b2 += e1;
    a4 += e0 * e0;
    b4 += e1 * e1;
  }
  double m2 = Sum(a2 + b2), m4 = Sum(a4 + b4);
  for (; i < n; ++i) {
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

double KurtosisFromRawSums(const double* raw_sums, size_t n) {
  if (n < 2) return 0.0;
  const double inv_n = 1.0 / static_cast<double>(n);
  const double mu = raw_sums[0] * inv_n, e2 = raw_sums[1] * inv_n, e3 = raw_sums[2] * inv_n,
               e4 = raw_sums[3] * inv_n;
  const double mu2 = mu * mu;
  const double m2 = e2 - mu2;
  const double m4 = e4 - 4.0 * mu * e3 + 6.0 * mu2 * e2 - 3.0 * mu2 * mu2;
  if (!(m2 > 0.0)) return 0.0;
  return m4 / (m2 * m2);
}

double RemoveMean(double* x, size_t n) {
  const double mu = Mean(x, n);
  for (size_t i = 0; i < n; ++i) x[i] -= mu;
  return mu;
}

double Median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return std::isnan(x); }),
               values.end());
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double FiniteMedian(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
      values.end());
  return Median(std::move(values));
}

std::vector<double> RunningMedian(const std::vector<double>& x, size_t half_width) {
  std::vector<double> out(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const size_t lo = i > half_width ? i - half_width : 0;
    const size_t hi = std::min(x.size(), i + half_width + 1);
    out[i] = FiniteMedian(std::vector<double>(x.begin() + static_cast<std::ptrdiff_t>(lo),
                                              x.begin() + static_cast<std::ptrdiff_t>(hi)));
  }
  return out;
}

}  // namespace bdx
