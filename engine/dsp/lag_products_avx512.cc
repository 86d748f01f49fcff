#include "engine/dsp/lag_products_avx512.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>

#if defined(__x86_64__) && defined(__GNUC__)
// GCC 12's AVX-512 headers trip -Wmaybe-uninitialized on their own _mm512_undefined_*
// (clang, which builds the fuzz targets, has no such warning and would warn of the name).
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#define BDX_HAVE_AVX512_KERNEL 1
#define BDX_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl,avx2,fma")))
#endif

namespace bdx::internal {

#ifdef BDX_HAVE_AVX512_KERNEL

bool HaveAvx512LagProducts() {
  static const bool have = __builtin_cpu_supports("avx512f") &&
                           __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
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
  // Rows of u on 64-byte boundaries, so that no 16-float load of them splits a cache line.
  u = reinterpret_cast<float*>((reinterpret_cast<uintptr_t>(u) + 63) & ~uintptr_t{63});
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
        // One 64-byte store per vector the tile loop loads (store forwarding works).
        const float* src0 = xb - i - q;
        const float* src1 = xb - i - q - 4;
        const bool live0 = q < rows, live1 = q + 4 < rows;
        float* uq = u + q * 2 * kBlock;
        for (size_t t = 0; t < bl8; t += 8) {
          const __m256 wt = _mm256_loadu_ps(wb + t);
          const __m256 lo =
              live0 ? _mm256_mul_ps(wt, _mm256_loadu_ps(src0 + t)) : _mm256_setzero_ps();
          const __m256 hi =
              live1 ? _mm256_mul_ps(wt, _mm256_loadu_ps(src1 + t)) : _mm256_setzero_ps();
          _mm512_store_ps(uq + 2 * t, _mm512_insertf32x8(_mm512_castps256_ps512(lo), hi, 1));
        }
      }
      for (int j = i; j < L; j += 4) {
        const int lags = std::min(4, L - j);
        const float* xs[4];
        for (int k = 0; k < 4; ++k) xs[k] = xb - (j + std::min(k, lags - 1));
        // 16 accumulators as named values (an array of them made GCC 12 spill in the loop).
        __m512 a00 = _mm512_setzero_ps(), a01 = a00, a02 = a00, a03 = a00, a10 = a00, a11 = a00,
               a12 = a00, a13 = a00, a20 = a00, a21 = a00, a22 = a00, a23 = a00, a30 = a00,
               a31 = a00, a32 = a00, a33 = a00;
        const float* u0 = u;
        const float* u1 = u + 2 * kBlock;
        const float* u2 = u + 4 * kBlock;
        const float* u3 = u + 6 * kBlock;
        for (size_t t = 0; t < bl8; t += 8) {
          const __m512 p0 = _mm512_load_ps(u0 + 2 * t), p1 = _mm512_load_ps(u1 + 2 * t),
                       p2 = _mm512_load_ps(u2 + 2 * t), p3 = _mm512_load_ps(u3 + 2 * t);
          const __m512 c0 = _mm512_broadcast_f32x8(_mm256_loadu_ps(xs[0] + t));
          a00 = _mm512_fmadd_ps(p0, c0, a00);
          a10 = _mm512_fmadd_ps(p1, c0, a10);
          a20 = _mm512_fmadd_ps(p2, c0, a20);
          a30 = _mm512_fmadd_ps(p3, c0, a30);
          const __m512 c1 = _mm512_broadcast_f32x8(_mm256_loadu_ps(xs[1] + t));
          a01 = _mm512_fmadd_ps(p0, c1, a01);
          a11 = _mm512_fmadd_ps(p1, c1, a11);
          a21 = _mm512_fmadd_ps(p2, c1, a21);
          a31 = _mm512_fmadd_ps(p3, c1, a31);
          const __m512 c2 = _mm512_broadcast_f32x8(_mm256_loadu_ps(xs[2] + t));
          a02 = _mm512_fmadd_ps(p0, c2, a02);
          a12 = _mm512_fmadd_ps(p1, c2, a12);
          a22 = _mm512_fmadd_ps(p2, c2, a22);
          a32 = _mm512_fmadd_ps(p3, c2, a32);
          const __m512 c3 = _mm512_broadcast_f32x8(_mm256_loadu_ps(xs[3] + t));
          a03 = _mm512_fmadd_ps(p0, c3, a03);
          a13 = _mm512_fmadd_ps(p1, c3, a13);
          a23 = _mm512_fmadd_ps(p2, c3, a23);
          a33 = _mm512_fmadd_ps(p3, c3, a33);
        }
        const __m512 acc[4][4] = {
            {a00, a01, a02, a03}, {a10, a11, a12, a13}, {a20, a21, a22, a23}, {a30, a31, a32, a33}};
        const bool full = bl8 == bl && lags == 4;
        for (int q = 0; q < 4; ++q) {
          // Entries (q, k) in the low halves, (q + 4, k) in the high halves; ordered so that
          // the sums come out as [(q, 0…3), (q + 4, 0…3)].
          __m512d v[8];
          for (int k = 0; k < 4; ++k) {
            const int slot = (k & 1) * 4 + (k >> 1);  // k = 0 1 2 3 → 0 4 1 5
            v[slot] = _mm512_cvtps_pd(_mm512_castps512_ps256(acc[q][k]));
            v[slot + 2] = _mm512_cvtps_pd(_mm512_extractf32x8_ps(acc[q][k], 1));
          }
          const __m512d sums = HorizontalSums8(v);
          if (full) {
            if (q < rows) {
              double* o = out + (i + q) * ld + j;
              _mm256_storeu_pd(o, _mm256_add_pd(_mm256_loadu_pd(o), _mm512_castpd512_pd256(sums)));
            }
            if (q + 4 < rows) {
              double* o = out + (i + q + 4) * ld + j;
              _mm256_storeu_pd(o,
                               _mm256_add_pd(_mm256_loadu_pd(o), _mm512_extractf64x4_pd(sums, 1)));
            }
            continue;
          }
          alignas(64) double sum_of[8];  // (q, 0…3), (q + 4, 0…3)
          _mm512_store_pd(sum_of, sums);
          for (int h = 0; h < 2; ++h) {
            const int r = q + 4 * h;
            if (r >= rows) continue;
            for (int k = 0; k < lags; ++k) {
              double sum = sum_of[4 * h + k];
              for (size_t t = bl8; t < bl; ++t)
                sum +=
                    static_cast<double>(wb[t] * xb[static_cast<ptrdiff_t>(t) - i - r]) * xs[k][t];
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
void WeightedLagProductsFloatAvx512(const float*, const float*, size_t, int, float*, double*, int) {
}

#endif

}  // namespace bdx::internal
