// EVA blind deconvolution: the eigenvector algorithm of Jelonnek & Kammeyer (paper §6.1,
// reference/formulas.md). An FIR equalizer f of length L turns the AR residual x into
// y(n) = Σ_{i=0}^{L−1} f_i x(n−i), chosen to maximise |c₄(y)| subject to E[y²] fixed, which
// for impacts through a transmission path undoes the path and sharpens the impacts.
//
// Update (one iteration), with x_n = [x(n), …, x(n−L+1)]ᵀ, z(n) the previous output (the
// reference), all expectations sample means over the same M samples:
//   R_ij = E[x(n−i) x(n−j)]
//   C_ij = cum(z, z, x_i, x_j) = E[z² x_i x_j] − E[z²] R_ij − 2 E[z x_i] E[z x_j]
//   C f = λ R f   (generalised symmetric-definite problem: R = GGᵀ by Cholesky,
//                  A = G⁻¹ C G⁻ᵀ, A v = λ v, f = G⁻ᵀ v)
//   f ← eigenvector of the largest |λ|, normalised to ‖f‖ = 1, sign so that its largest
//       coefficient is positive; z ← fᵀ x_n.
// Iterations stop when 1 − |f_k · f_{k−1}| < tolerance, when an iteration raises the output
// kurtosis by less than kurtosis_tolerance (relative; after the kurtosis has risen quickly for
// a few iterations EVA creeps for tens more at < 0.3 % each: on the CWRU records stopping
// there changes the output kurtosis by < 0.1 %), or after max_iterations; the
// iterate with the highest output kurtosis is kept (guards against a late oscillation).
//
// Filter length (chosen iteratively, as the paper describes): candidates L = min_length,
// 2·min_length, … up to max_length; each starts from the previous length's best filter,
// centred (the first from a centred unit spike, i.e. z = delayed x); the length whose output
// kurtosis is highest is kept, and the search stops when doubling L no longer raises the
// kurtosis by more than min_kurtosis_gain (relative).
//
// Cost per iteration: N·L²/2 multiply-adds for E[z² x_i x_j] (lag_products.h), N·L for the
// output z, the rest O(L³): E[z x_i] = (R f)_i and E[z²] = fᵀ R f over the same samples, and
// only the two extreme eigenvalues of A are found (tridiagonal.h). R is computed once per
// window, by the exact sliding update of its lag sums.
#ifndef BEARINGDX_ENGINE_DSP_EVA_H_
#define BEARINGDX_ENGINE_DSP_EVA_H_

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace bdx {

struct EvaOptions {
  int min_length = 8;       // first equalizer length tried, taps
  int max_length = 64;      // longest equalizer length tried, taps
  int max_iterations = 30;  // per length
  double tolerance = 1e-6;  // stop when 1 − |f_k · f_{k−1}| falls below this
  // ... or when an iteration raises the output kurtosis by less than this fraction (0: never).
  double kurtosis_tolerance = 3e-3;
  // Doubling L must raise the output kurtosis by more than this fraction to continue.
  double min_kurtosis_gain = 0.02;
  bool IsValid(std::string* error) const;
};

struct EvaResult {
  int length = 0;      // chosen L, taps
  int iterations = 0;  // total iterations over all lengths
  // Multiply-adds spent, for the arithmetic limit (bench/chain_bench --stages): the E[z² x_i
  // x_j] kernel, N·L(L+1)/2 per iteration (float), and the FIR outputs, N·L per pass (double).
  double kernel_multiply_adds = 0;
  double filter_multiply_adds = 0;
  double kurtosis = 0;       // of the output
  size_t output_offset = 0;  // y[m] is aligned with x[m + output_offset] (before filter delay)
};

// Per-thread workspace; buffers for windows up to max_samples and lengths up to max_length are
// allocated in the constructor. Run allocates nothing.
class EvaDeconvolver {
 public:
  EvaDeconvolver(size_t max_samples, int max_length);
  ~EvaDeconvolver();

  // Deconvolves x (n samples, n > 4·max_length), writes y (n − max_length + 1 samples) and
  // returns its length. options.max_length must not exceed the constructor's.
  size_t Run(const double* x, size_t n, const EvaOptions& options, double* y, EvaResult* result);

  // Allocates the Eigen workspaces for the candidate lengths of `options` (Run does it on
  // first use; call it up front to keep Run allocation-free from the first window).
  void Prepare(const EvaOptions& options);

  // The chosen filter f_0 … f_{L−1}.
  const double* filter() const { return best_filter_.data(); }

 private:
  struct LengthWorkspace;
  // Runs EVA at one length starting from `init` (length L); returns the best kurtosis and
  // leaves the best filter in `best`.
  double RunLength(LengthWorkspace& ws, const double* xw, size_t m, const EvaOptions& options,
                   const double* init, double* best, EvaResult* result);
  void TridiagonalExtremeEigenvector(LengthWorkspace& ws, double lambda, bool top, double spread);
  // y_ ← f * x over the M output samples, wf_ ← y_² in float; returns y_'s kurtosis and
  // counts the pass in result->filter_multiply_adds.
  double FilterAndKurtosis(const double* xw, size_t m, const double* f, int L, EvaResult* result);

  size_t max_samples_;
  int max_length_;
  std::vector<double> x_;       // mean-removed input
  std::vector<double> y_;       // current output
  bool y_is_best_ = false;      // RunLength: y_ is the output of the filter it left in `best`
  std::vector<float> xf_;       // x_ in float, for the lag-product kernel
  const float* xwf_ = nullptr;  // xf_ at the first output sample
  std::vector<float> wf_;       // y², float
  std::vector<float> uf_;       // kernel scratch
  std::vector<double> r_full_;  // R for max_length (row-major, ld = max_length)
  std::vector<double> best_filter_;
  std::vector<double> init_;
  std::vector<double> candidate_;
  std::vector<std::unique_ptr<LengthWorkspace>> workspaces_;  // one per candidate length
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_EVA_H_
