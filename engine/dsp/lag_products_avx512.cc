#include "engine/dsp/lag_products_avx512.h"

#include <algorithm>
#include <cstddef>

#if defined(__x86_64__) && defined(__GNUC__)
// GCC 12's AVX-512 headers trip -Wmaybe-uninitialized on their own _mm512_undefined_*.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#define BDX_HAVE_AVX512_KERNEL 1
#define BDX_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl,avx2,fma")))
#endif

namespace bdx::internal {

#ifdef BDX_HAVE_AVX512_KERNEL

bool HaveAvx512LagProducts() {
  static const bool have = __builtin_cpu_supports("avx512f") &&
                           __builtin_cpu_supports("avx512dq") &&
                           __builtin_cpu_supports("avx512vl");
  return have;
}

namespace {

// Sums of the 8 lanes of eight double vectors v[0…7]: returns
// [Σv0, Σv4, Σv1, Σv5, Σv2, Σv6, Σv3, Σv7].
BDX_AVX512 inline __m512d HorizontalSums8(const __m512d* v) {
  __m512d s[4];
  for (int p = 0; p < 4; ++p) {
    const __m512d a = _mm512_shuffle_f64x2(v[2 * p], v[2 * p + 1], 0x44);  // q0 q1 | q0 q1
    const __m512d b = _mm512_shuffle_f64x2(v[2 * p], v[2 * p + 1], 0xEE);  // q2 q3 | q2 q3
    s[p] = _mm512_add_pd(a, b);
  }
  __m512d t[2];
  for (int p = 0; p < 2; ++p) {
    const __m512d a = _mm512_shuffle_f64x2(s[2 * p], s[2 * p + 1], 0x88);
    const __m512d b = _mm512_shuffle_f64x2(s[2 * p], s[2 * p + 1], 0xDD);
    t[p] = _mm512_add_pd(a, b);  // [v0 ×2, v1 ×2, v2 ×2, v3 ×2] partial pairs
  }
  return _mm512_add_pd(_mm512_unpacklo_pd(t[0], t[1]), _mm512_unpackhi_pd(t[0], t[1]));
}

}  // namespace

BDX_AVX512
void WeightedLagProductsFloatAvx512(const float* x, const float* w, size_t m, int L, float* u,
                                    double* out, int ld) {
  constexpr size_t kBlock = 256;  // as the 8-lane kernel: lanes sum ≤ 32 products in float
  for (int i = 0; i < L; ++i)
    for (int j = 0; j < L; ++j) out[i * ld + j] = 0.0;
  for (size_t t0 = 0; t0 < m; t0 += kBlock) {
    const size_t bl = std::min(kBlock, m - t0);
    const size_t bl8 = bl & ~static_cast<size_t>(7);
    const float* xb = x + t0;
    const float* wb = w + t0;
    for (int i = 0; i < L; i += 8) {
      const int rows = std::min(8, L - i);
      // Row pair q = (q, q + 4) interleaved by 8: u[q·2·kBlock + 16·s + h·8 + l] =
      // w(t) x(t − i − q − 4h), t = 8s + l; rows past L are zero.
      for (int q = 0; q < 4; ++q) {
        float* uq = u + q * 2 * kBlock;
        for (int h = 0; h < 2; ++h) {
          const int r = q + 4 * h;
          float* dst = uq + h * 8;
          if (r < rows) {
            const float* src = xb - i - r;
            for (size_t t = 0; t < bl8; t += 8)
              _mm256_storeu_ps(dst + 2 * t,
                               _mm256_mul_ps(_mm256_loadu_ps(wb + t), _mm256_loadu_ps(src + t)));
          } else {
            for (size_t t = 0; t < bl8; t += 8) _mm256_storeu_ps(dst + 2 * t, _mm256_setzero_ps());
          }
        }
      }
      for (int j = i; j < L; j += 4) {
        const int lags = std::min(4, L - j);
        const float* xs[4];
        for (int k = 0; k < 4; ++k) xs[k] = xb - (j + std::min(k, lags - 1));
        __m512 acc[4][4];
        for (int q = 0; q < 4; ++q)
          for (int k = 0; k < 4; ++k) acc[q][k] = _mm512_setzero_ps();
        for (size_t t = 0; t < bl8; t += 8) {
          const __m512 c0 = _mm512_broadcast_f32x8(_mm256_loadu_ps(xs[0] + t));
          const __m512 c1 = _mm512_broadcast_f32x8(_mm256_loadu_ps(xs[1] + t));
          const __m512 c2 = _mm512_broadcast_f32x8(_mm256_loadu_ps(xs[2] + t));
          const __m512 c3 = _mm512_broadcast_f32x8(_mm256_loadu_ps(xs[3] + t));
          for (int q = 0; q < 4; ++q) {
            const __m512 p = _mm512_loadu_ps(u + q * 2 * kBlock + 2 * t);
            acc[q][0] = _mm512_fmadd_ps(p, c0, acc[q][0]);
            acc[q][1] = _mm512_fmadd_ps(p, c1, acc[q][1]);
            acc[q][2] = _mm512_fmadd_ps(p, c2, acc[q][2]);
            acc[q][3] = _mm512_fmadd_ps(p, c3, acc[q][3]);
          }
        }
        for (int q = 0; q < 4; ++q) {
          // Entries (q, k) in the low halves, (q + 4, k) in the high halves.
          __m512d v[8];
          for (int k = 0; k < 4; ++k) {
            v[k] = _mm512_cvtps_pd(_mm512_castps512_ps256(acc[q][k]));
            v[4 + k] = _mm512_cvtps_pd(_mm512_extractf32x8_ps(acc[q][k], 1));
          }
          alignas(64) double sums[8];  // (q,0) (q+4,0) (q,1) (q+4,1) …
          _mm512_store_pd(sums, HorizontalSums8(v));
          for (int h = 0; h < 2; ++h) {
            const int r = q + 4 * h;
            if (r >= rows) continue;
            for (int k = 0; k < lags; ++k) {
              double sum = sums[2 * k + h];
              for (size_t t = bl8; t < bl; ++t)
                sum += static_cast<double>(wb[t] * xb[static_cast<ptrdiff_t>(t) - i - r]) *
                       xs[k][t];
              out[(i + r) * ld + j + k] += sum;
            }
          }
        }
      }
    }
  }
  // Tiles filled entries with j ≥ i − 7 (those below the diagonal are overwritten here).
  for (int i = 0; i < L; ++i)
    for (int k = i + 1; k < L; ++k) out[k * ld + i] = out[i * ld + k];
}

#else

bool HaveAvx512LagProducts() { return false; }
void WeightedLagProductsFloatAvx512(const float*, const float*, size_t, int, float*, double*,
                                    int) {}

#endif

}  // namespace bdx::internal
