#include "engine/dsp/stats.h"

#include <algorithm>
#include <cmath>
#include <cstring>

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

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BDX_MULTIVERSION \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define BDX_MULTIVERSION
#endif

namespace {

typedef double V8 __attribute__((vector_size(64)));

inline V8 Load(const double* p) {
  V8 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

inline double Sum(V8 v) {
  return ((v[0] + v[4]) + (v[1] + v[5])) + ((v[2] + v[6]) + (v[3] + v[7]));
}

}  // namespace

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

double RemoveMean(double* x, size_t n) {
  const double mu = Mean(x, n);
  for (size_t i = 0; i < n; ++i) x[i] -= mu;
  return mu;
}

double FiniteMedian(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
      values.end());
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace bdx
