// The 8-lane double vectors of the chain's hot loops (GCC vector extensions), and the
// multiversioning that compiles each such loop for AVX-512, AVX2 and the baseline, chosen at
// run time. Internal to engine/dsp.
#ifndef BEARINGDX_ENGINE_DSP_SIMD_H_
#define BEARINGDX_ENGINE_DSP_SIMD_H_

#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BDX_MULTIVERSION \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define BDX_MULTIVERSION
#endif

namespace bdx::simd {

typedef double V8 __attribute__((vector_size(64)));

// An unaligned load of a vector V of elements T (memcpy: no alignment or aliasing assumed).
template <typename V, typename T>
inline V LoadVector(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

inline V8 Load(const double* p) { return LoadVector<V8>(p); }

// Sum of the 8 lanes, in a fixed order.
inline double Sum(V8 v) {
  return ((v[0] + v[4]) + (v[1] + v[5])) + ((v[2] + v[6]) + (v[3] + v[7]));
}

// sums[0 … 3] += x, x², x³, x⁴ (for a kurtosis from raw sums, stats.h), lane by lane or for
// one value.
template <typename T>
inline void AddPowerSums(T x, T* sums) {
  const T x2 = x * x;
  sums[0] += x;
  sums[1] += x2;
  sums[2] += x2 * x;
  sums[3] += x2 * x2;
}

}  // namespace bdx::simd

#endif  // BEARINGDX_ENGINE_DSP_SIMD_H_
