// FFTW-backed real and complex transforms of one size with plans made once and shared.
//
// fftw_plan_* is not thread-safe, so every plan is created under one process-wide mutex and
// cached for the life of the process; execution uses FFTW's new-array functions
// (fftw_execute_dft_r2c etc.), which are thread-safe, on caller-owned buffers. Buffers must come
// from AlignedVector so that their SIMD alignment matches the one the plan was made with.
#ifndef BEARINGDX_ENGINE_DSP_FFT_H_
#define BEARINGDX_ENGINE_DSP_FFT_H_

#include <complex>
#include <cstddef>
#include <new>
#include <vector>

namespace bdx {

// std::allocator replacement that returns fftw_malloc'ed (SIMD-aligned) memory.
template <typename T>
struct FftwAllocator {
  using value_type = T;
  FftwAllocator() = default;
  template <typename U>
  FftwAllocator(const FftwAllocator<U>&) {}
  T* allocate(size_t n);
  void deallocate(T* p, size_t) noexcept;
  template <typename U>
  bool operator==(const FftwAllocator<U>&) const {
    return true;
  }
};

void* FftwAlignedMalloc(size_t bytes);
void FftwAlignedFree(void* p) noexcept;

template <typename T>
T* FftwAllocator<T>::allocate(size_t n) {
  void* p = FftwAlignedMalloc(n * sizeof(T));
  if (p == nullptr) throw std::bad_alloc();
  return static_cast<T*>(p);
}
template <typename T>
void FftwAllocator<T>::deallocate(T* p, size_t) noexcept {
  FftwAlignedFree(p);
}

template <typename T>
using AlignedVector = std::vector<T, FftwAllocator<T>>;
using Complex = std::complex<double>;

// Smallest power of two ≥ n (n ≥ 1).
size_t NextPowerOfTwo(size_t n);

// Creates (once per process) the real and complex plans of every power of two from 16 to
// NextPowerOfTwo(max_n), so that later RealFft/ComplexFft objects of those sizes are cache hits
// that allocate nothing.
void PrepareFftPlans(size_t max_n);

// Real-to-complex transform of length n (n/2 + 1 bins) and its inverse. Unnormalised: Inverse
// (Forward(x)) = n·x. Cheap to copy (holds two shared plan handles).
class RealFft {
 public:
  RealFft() = default;
  explicit RealFft(size_t n);
  size_t size() const { return n_; }
  size_t bins() const { return n_ / 2 + 1; }
  // Out of place only. in: n reals, out: n/2 + 1 bins; both from AlignedVector; `in` is kept.
  void Forward(const double* in, Complex* out) const;
  // in: n/2 + 1 bins (overwritten as scratch), out: n reals.
  void Inverse(Complex* in, double* out) const;

 private:
  size_t n_ = 0;
  void* forward_ = nullptr;  // fftw_plan, owned by the process-wide cache
  void* inverse_ = nullptr;
};

// Complex-to-complex transform of length n, out of place (in != out). Unnormalised like
// RealFft.
class ComplexFft {
 public:
  ComplexFft() = default;
  explicit ComplexFft(size_t n);
  size_t size() const { return n_; }
  void Forward(const Complex* in, Complex* out) const;
  void Inverse(const Complex* in, Complex* out) const;

 private:
  size_t n_ = 0;
  void* forward_ = nullptr;
  void* inverse_ = nullptr;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_FFT_H_
