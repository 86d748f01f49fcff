// The O(N·L²) inner kernel of EVA: weighted lag products of one signal, SIMD (AVX-512, AVX2
// or SSE2 chosen at run time by function multiversioning).
#ifndef BEARINGDX_ENGINE_DSP_LAG_PRODUCTS_H_
#define BEARINGDX_ENGINE_DSP_LAG_PRODUCTS_H_

#include <cstddef>

namespace bdx {

// For 0 ≤ i ≤ j < L: out[i·ld + j] = out[j·ld + i] = Σ_{t=0}^{m−1} w[t] · x[t−i] · x[t−j].
// x must be readable from x[−(L−1)] to x[m−1]. u: scratch of ≥ 1024 doubles.
void WeightedLagProducts(const double* x, const double* w, size_t m, int L, double* u, double* out,
                         int ld);

// The same from float data (products and in-block sums in float, block sums in double):
// relative error ~1e-6 of the largest entry, at twice the speed. u: scratch of ≥ 2064 floats.
// Each of the 8 lanes of an entry sums the float products of every 8th sample of a 256-sample
// block; the lane sums are added in double. With AVX-512 the same lanes run two entries per
// 16-float vector (lag_products_avx512.h): same result, up to the order of those double sums.
void WeightedLagProductsFloat(const float* x, const float* w, size_t m, int L, float* u,
                              double* out, int ld);

// FIR filter y[t] = Σ_{k=0}^{L−1} c[k] · x[t−k], t = 0 … m−1 (x readable from x[−(L−1)]),
// computed in L1-sized blocks.
void FirFilter(const double* x, size_t m, const double* c, int L, double* y);

// FirFilter (the same y, bit for bit), and while each output is in registers
// w_float[t] = y[t]² (the double square rounded to float) and the raw sums
// raw_sums[0 … 3] = Σ y, Σ y², Σ y³, Σ y⁴ (for KurtosisFromRawSums, stats.h).
void FirFilterWithSquares(const double* x, size_t m, const double* c, int L, double* y,
                          float* w_float, double* raw_sums);

// Σ_{t=0}^{m−1} a[t] · b[t].
double Dot(const double* a, const double* b, size_t m);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_LAG_PRODUCTS_H_
