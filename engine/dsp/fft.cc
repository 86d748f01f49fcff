#include "engine/dsp/fft.h"

#include <fftw3.h>

#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace bdx {
namespace {

// Plan kinds in the cache.
enum class Kind { kR2c, kC2r, kC2cForward, kC2cInverse };

std::mutex& PlanMutex() {
  static std::mutex mu;
  return mu;
}

// Plans live until the process ends: they are small, few (one per size and kind), and sharing
// them makes a new workspace cheap once a size has been seen.
fftw_plan GetPlan(Kind kind, size_t n) {
  std::lock_guard<std::mutex> lock(PlanMutex());
  static std::map<std::pair<int, size_t>, fftw_plan>* cache =
      new std::map<std::pair<int, size_t>, fftw_plan>();
  const auto key = std::make_pair(static_cast<int>(kind), n);
  if (auto it = cache->find(key); it != cache->end()) return it->second;
  const int len = static_cast<int>(n);
  // Planning arrays: the new-array execute functions require the same alignment, which
  // fftw_malloc (and so AlignedVector) guarantees.
  double* re = fftw_alloc_real(n + 2);
  fftw_complex* c1 = fftw_alloc_complex(n);
  fftw_complex* c2 = fftw_alloc_complex(n);
  fftw_plan plan = nullptr;
  // FFTW_ESTIMATE: planning must not take seconds when a server worker starts; for the power
  // of two sizes used here its choice is within a few percent of FFTW_MEASURE.
  const unsigned flags = FFTW_ESTIMATE;
  switch (kind) {
    case Kind::kR2c:
      plan = fftw_plan_dft_r2c_1d(len, re, c1, flags | FFTW_PRESERVE_INPUT);
      break;
    case Kind::kC2r:
      plan = fftw_plan_dft_c2r_1d(len, c1, re, flags | FFTW_DESTROY_INPUT);
      break;
    case Kind::kC2cForward:
      plan = fftw_plan_dft_1d(len, c1, c2, FFTW_FORWARD, flags);
      break;
    case Kind::kC2cInverse:
      plan = fftw_plan_dft_1d(len, c1, c2, FFTW_BACKWARD, flags);
      break;
  }
  fftw_free(re);
  fftw_free(c1);
  fftw_free(c2);
  if (plan == nullptr) throw std::runtime_error("FFTW could not plan a transform");
  cache->emplace(key, plan);
  return plan;
}

}  // namespace

void* FftwAlignedMalloc(size_t bytes) { return fftw_malloc(bytes == 0 ? 1 : bytes); }
void FftwAlignedFree(void* p) noexcept { fftw_free(p); }

size_t NextPowerOfTwo(size_t n) {
  size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

void PrepareFftPlans(size_t max_n) {
  const size_t top = NextPowerOfTwo(max_n);
  for (size_t n = 16; n <= top; n <<= 1) {
    GetPlan(Kind::kR2c, n);
    GetPlan(Kind::kC2r, n);
    GetPlan(Kind::kC2cForward, n);
    GetPlan(Kind::kC2cInverse, n);
  }
}

RealFft::RealFft(size_t n)
    : n_(n), forward_(GetPlan(Kind::kR2c, n)), inverse_(GetPlan(Kind::kC2r, n)) {}

void RealFft::Forward(const double* in, Complex* out) const {
  fftw_execute_dft_r2c(static_cast<fftw_plan>(forward_), const_cast<double*>(in),
                       reinterpret_cast<fftw_complex*>(out));
}

void RealFft::Inverse(Complex* in, double* out) const {
  fftw_execute_dft_c2r(static_cast<fftw_plan>(inverse_), reinterpret_cast<fftw_complex*>(in), out);
}

ComplexFft::ComplexFft(size_t n)
    : n_(n), forward_(GetPlan(Kind::kC2cForward, n)), inverse_(GetPlan(Kind::kC2cInverse, n)) {}

void ComplexFft::Forward(const Complex* in, Complex* out) const {
  fftw_execute_dft(static_cast<fftw_plan>(forward_),
                   reinterpret_cast<fftw_complex*>(const_cast<Complex*>(in)),
                   reinterpret_cast<fftw_complex*>(out));
}

void ComplexFft::Inverse(const Complex* in, Complex* out) const {
  fftw_execute_dft(static_cast<fftw_plan>(inverse_),
                   reinterpret_cast<fftw_complex*>(const_cast<Complex*>(in)),
                   reinterpret_cast<fftw_complex*>(out));
}

}  // namespace bdx
