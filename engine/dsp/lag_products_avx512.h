// The two implementations behind WeightedLagProductsFloat (lag_products.h), internal to
// engine/dsp (and its tests).
#ifndef BEARINGDX_ENGINE_DSP_LAG_PRODUCTS_AVX512_H_
#define BEARINGDX_ENGINE_DSP_LAG_PRODUCTS_AVX512_H_

#include <cstddef>

namespace bdx::internal {

// WeightedLagProductsFloat with 8-float vectors (any x86-64 or other CPU); what
// WeightedLagProductsFloat runs without AVX-512. u: scratch of ≥ 1024 floats.
void WeightedLagProductsFloat8(const float* x, const float* w, size_t m, int L, float* u,
                               double* out, int ld);

// True when this build has the AVX-512 kernel and the CPU runs it (F, DQ, VL).
bool HaveAvx512LagProducts();

// WeightedLagProductsFloat with 16-float vectors. Each vector holds the 8 lanes of two entries
// (rows r and r + 4 of an 8-row tile), so every lane accumulates exactly the float products the
// 8-lane kernel does, in the same order, within the same 256-sample blocks: the result is the
// same up to the order of the (float-valued) double sums of lanes and blocks, i.e. identical in
// nearly every entry and otherwise within a few ulps of double. u: scratch of ≥ 2064 floats.
// Only call when HaveAvx512LagProducts().
void WeightedLagProductsFloatAvx512(const float* x, const float* w, size_t m, int L, float* u,
                                    double* out, int ld);

}  // namespace bdx::internal

#endif  // BEARINGDX_ENGINE_DSP_LAG_PRODUCTS_AVX512_H_
