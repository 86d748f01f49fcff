#include "engine/dsp/lag_products.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "engine/dsp/lag_products_avx512.h"
#include "engine/dsp/simd.h"

namespace bdx {
namespace {

using simd::Load;
using simd::Sum;
using simd::V8;

typedef double V4 __attribute__((vector_size(32)));

inline V4 Load4(const double* p) { return simd::LoadVector<V4>(p); }

inline double Sum4(V4 v) { return (v[0] + v[2]) + (v[1] + v[3]); }

typedef float F8 __attribute__((vector_size(32)));

inline F8 LoadF8(const float* p) { return simd::LoadVector<F8>(p); }

inline double SumF8(F8 v) {
  return (static_cast<double>(v[0]) + v[4] + v[1] + v[5]) +
         (static_cast<double>(v[2]) + v[6] + v[3] + v[7]);
}
}  // namespace

BDX_MULTIVERSION
double Dot(const double* a, const double* b, size_t m) {
  V8 acc0 = {0}, acc1 = {0};
  size_t t = 0;
  for (; t + 16 <= m; t += 16) {
    acc0 += Load(a + t) * Load(b + t);
    acc1 += Load(a + t + 8) * Load(b + t + 8);
  }
  for (; t + 8 <= m; t += 8) acc0 += Load(a + t) * Load(b + t);
  double s = Sum(acc0 + acc1);
  for (; t < m; ++t) s += a[t] * b[t];
  return s;
}

namespace {

// The moments' share of one output vector: w_float ← float(y²), sums += y, y², y³, y⁴.
__attribute__((always_inline)) inline void AddSquares(V8 y, float* w_float, V8* sums) {
  const V8 y2 = y * y;
  for (int l = 0; l < 8; ++l) w_float[l] = static_cast<float>(y2[l]);
  simd::AddPowerSums(y, sums);
}

// FirFilter's loops; with kSquares also AddSquares on every output while it is in registers.
template <bool kSquares>
__attribute__((always_inline)) inline void FirCore(const double* x, size_t m, const double* c,
                                                   int L, double* y, float* w_float,
                                                   double* raw_sums) {
  // 32 outputs per pass held in registers, taps innermost: one load and one multiply-add per
  // tap and vector, no store until the output is complete. Every y[t] is formed by the same
  // operations in the same order as the textbook loop (c_0·x[t], then += c_k·x[t−k] for
  // k = 1 … L−1), so the result does not depend on the blocking.
  V8 sums[4] = {};
  size_t t = 0;
  for (; t + 32 <= m; t += 32) {
    const double* xt = x + t;
    const double c0 = c[0];
    V8 a0 = c0 * Load(xt), a1 = c0 * Load(xt + 8), a2 = c0 * Load(xt + 16), a3 = c0 * Load(xt + 24);
    for (int k = 1; k < L; ++k) {
      const double ck = c[k];
      const double* src = xt - k;
      a0 += ck * Load(src);
      a1 += ck * Load(src + 8);
      a2 += ck * Load(src + 16);
      a3 += ck * Load(src + 24);
    }
    std::memcpy(y + t, &a0, sizeof(a0));
    std::memcpy(y + t + 8, &a1, sizeof(a1));
    std::memcpy(y + t + 16, &a2, sizeof(a2));
    std::memcpy(y + t + 24, &a3, sizeof(a3));
    if constexpr (kSquares) {
      AddSquares(a0, w_float + t, sums);
      AddSquares(a1, w_float + t + 8, sums);
      AddSquares(a2, w_float + t + 16, sums);
      AddSquares(a3, w_float + t + 24, sums);
    }
  }
  // The last < 32 outputs tap by tap through memory, so that each step is one multiply-add
  // whatever the compiler contracts.
  for (size_t i = t; i < m; ++i) y[i] = c[0] * x[i];
  for (int k = 1; k < L; ++k) {
    const double ck = c[k];
    for (size_t i = t; i < m; ++i) y[i] += ck * x[static_cast<ptrdiff_t>(i) - k];
  }
  if constexpr (kSquares) {
    for (int p = 0; p < 4; ++p) raw_sums[p] = Sum(sums[p]);
    for (size_t i = t; i < m; ++i) {
      w_float[i] = static_cast<float>(y[i] * y[i]);
      simd::AddPowerSums(y[i], raw_sums);
    }
  }
}

}  // namespace

BDX_MULTIVERSION
void FirFilter(const double* x, size_t m, const double* c, int L, double* y) {
  FirCore<false>(x, m, c, L, y, nullptr, nullptr);
}

BDX_MULTIVERSION
void FirFilterWithSquares(const double* x, size_t m, const double* c, int L, double* y,
                          float* w_float, double* raw_sums) {
  FirCore<true>(x, m, c, L, y, w_float, raw_sums);
}

BDX_MULTIVERSION
void WeightedLagProducts(const double* x, const double* w, size_t m, int L, double* u, double* out,
                         int ld) {
  // Blocked over t so that everything a block touches (x, two rows of u) stays in L1, and
  // tiled 2 (i) × 4 (j) in registers: 6 vector loads per 8 vector FMAs.
  constexpr size_t kBlock = 512;
  for (int i = 0; i < L; ++i)
    for (int j = 0; j < L; ++j) out[i * ld + j] = 0.0;
  double* u0 = u;
  double* u1 = u + kBlock;
  for (size_t t0 = 0; t0 < m; t0 += kBlock) {
    const size_t bl = std::min(kBlock, m - t0);
    const size_t bl4 = bl & ~static_cast<size_t>(3);
    const double* xb = x + t0;
    const double* wb = w + t0;
    for (int i = 0; i < L; i += 2) {
      const bool pair = i + 1 < L;
      for (size_t t = 0; t < bl; ++t) u0[t] = wb[t] * xb[static_cast<ptrdiff_t>(t) - i];
      if (pair)
        for (size_t t = 0; t < bl; ++t) u1[t] = wb[t] * xb[static_cast<ptrdiff_t>(t) - i - 1];
      int j = i;
      for (; j + 4 <= L; j += 4) {
        const double* x0 = xb - j;
        V4 a00 = {0}, a01 = {0}, a02 = {0}, a03 = {0};
        V4 a10 = {0}, a11 = {0}, a12 = {0}, a13 = {0};
        for (size_t t = 0; t < bl4; t += 4) {
          const V4 p = Load4(u0 + t);
          const V4 q = Load4(u1 + t);
          const V4 c0 = Load4(x0 + t), c1 = Load4(x0 + t - 1), c2 = Load4(x0 + t - 2),
                   c3 = Load4(x0 + t - 3);
          a00 += p * c0;
          a01 += p * c1;
          a02 += p * c2;
          a03 += p * c3;
          a10 += q * c0;
          a11 += q * c1;
          a12 += q * c2;
          a13 += q * c3;
        }
        double s0[4] = {Sum4(a00), Sum4(a01), Sum4(a02), Sum4(a03)};
        double s1[4] = {Sum4(a10), Sum4(a11), Sum4(a12), Sum4(a13)};
        for (size_t t = bl4; t < bl; ++t)
          for (int k = 0; k < 4; ++k) {
            s0[k] += u0[t] * x0[static_cast<ptrdiff_t>(t) - k];
            s1[k] += u1[t] * x0[static_cast<ptrdiff_t>(t) - k];
          }
        for (int k = 0; k < 4; ++k) {
          out[i * ld + j + k] += s0[k];
          if (pair) out[(i + 1) * ld + j + k] += s1[k];
        }
      }
      for (; j < L; ++j) {
        out[i * ld + j] += Dot(u0, xb - j, bl);
        if (pair) out[(i + 1) * ld + j] += Dot(u1, xb - j, bl);
      }
    }
  }
  // Rows were filled for j ≥ i (and row i+1 also at j = i, below its diagonal): mirror the
  // upper triangle.
  for (int i = 0; i < L; ++i)
    for (int k = i + 1; k < L; ++k) out[k * ld + i] = out[i * ld + k];
}

namespace internal {

BDX_MULTIVERSION
void WeightedLagProductsFloat8(const float* x, const float* w, size_t m, int L, float* u,
                               double* out, int ld) {
  // As WeightedLagProducts, 8 floats per vector and a 4 (i) × 4 (j) register tile: 8 vector
  // loads per 16 vector FMAs. Each lane sums ≤ 32 products of a 256-sample block in float;
  // blocks are summed in double.
  constexpr size_t kBlock = 256;
  for (int i = 0; i < L; ++i)
    for (int j = 0; j < L; ++j) out[i * ld + j] = 0.0;
  for (size_t t0 = 0; t0 < m; t0 += kBlock) {
    const size_t bl = std::min(kBlock, m - t0);
    const size_t bl8 = bl & ~static_cast<size_t>(7);
    const float* xb = x + t0;
    const float* wb = w + t0;
    for (int i = 0; i < L; i += 4) {
      const int rows = std::min(4, L - i);
      // u_r(t) = w(t) x(t − i − r); rows past L are zero (their results are dropped).
      for (int r = 0; r < 4; ++r) {
        float* ur = u + r * kBlock;
        if (r < rows) {
          for (size_t t = 0; t < bl; ++t) ur[t] = wb[t] * xb[static_cast<ptrdiff_t>(t) - i - r];
        } else {
          for (size_t t = 0; t < bl; ++t) ur[t] = 0.0f;
        }
      }
      const float* u0 = u;
      const float* u1 = u + kBlock;
      const float* u2 = u + 2 * kBlock;
      const float* u3 = u + 3 * kBlock;
      for (int j = i; j < L; j += 4) {
        // Lags past L − 1 would read before x[−(L−1)]: clamp them to a valid lag and drop
        // the result.
        const int lags = std::min(4, L - j);
        const float* xs[4];
        for (int k = 0; k < 4; ++k) xs[k] = xb - (j + std::min(k, lags - 1));
        F8 acc[4][4] = {};
        for (size_t t = 0; t < bl8; t += 8) {
          const F8 c0 = LoadF8(xs[0] + t), c1 = LoadF8(xs[1] + t), c2 = LoadF8(xs[2] + t),
                   c3 = LoadF8(xs[3] + t);
          const F8 p0 = LoadF8(u0 + t), p1 = LoadF8(u1 + t), p2 = LoadF8(u2 + t),
                   p3 = LoadF8(u3 + t);
          acc[0][0] += p0 * c0;
          acc[0][1] += p0 * c1;
          acc[0][2] += p0 * c2;
          acc[0][3] += p0 * c3;
          acc[1][0] += p1 * c0;
          acc[1][1] += p1 * c1;
          acc[1][2] += p1 * c2;
          acc[1][3] += p1 * c3;
          acc[2][0] += p2 * c0;
          acc[2][1] += p2 * c1;
          acc[2][2] += p2 * c2;
          acc[2][3] += p2 * c3;
          acc[3][0] += p3 * c0;
          acc[3][1] += p3 * c1;
          acc[3][2] += p3 * c2;
          acc[3][3] += p3 * c3;
        }
        const float* us[4] = {u0, u1, u2, u3};
        for (int r = 0; r < rows; ++r)
          for (int k = 0; k < lags; ++k) {
            double sum = SumF8(acc[r][k]);
            for (size_t t = bl8; t < bl; ++t) sum += static_cast<double>(us[r][t]) * xs[k][t];
            out[(i + r) * ld + j + k] += sum;
          }
      }
    }
  }
  // Rows were filled for j ≥ i − 3 in tiles (entries below the diagonal are overwritten here).
  for (int i = 0; i < L; ++i)
    for (int k = i + 1; k < L; ++k) out[k * ld + i] = out[i * ld + k];
}

}  // namespace internal

void WeightedLagProductsFloat(const float* x, const float* w, size_t m, int L, float* u,
                              double* out, int ld) {
  if (internal::HaveAvx512LagProducts()) {
    internal::WeightedLagProductsFloatAvx512(x, w, m, L, u, out, ld);
  } else {
    internal::WeightedLagProductsFloat8(x, w, m, L, u, out, ld);
  }
}

}  // namespace bdx
