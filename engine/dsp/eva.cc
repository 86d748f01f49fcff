#include "engine/dsp/eva.h"

#include <algorithm>
#include <cmath>

#include "engine/dsp/lag_products.h"
#include "engine/dsp/stats.h"
#include "engine/dsp/tridiagonal.h"

namespace bdx {

bool EvaOptions::IsValid(std::string* error) const {
  if (min_length < 2) {
    *error = "eva min_length must be >= 2";
    return false;
  }
  if (max_length < min_length || max_length > 512) {
    *error = "eva max_length must be in [min_length, 512]";
    return false;
  }
  if (max_iterations < 1) {
    *error = "eva max_iterations must be >= 1";
    return false;
  }
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    *error = "eva tolerance must be in (0, 1)";
    return false;
  }
  if (!(kurtosis_tolerance >= 0.0)) {
    *error = "eva kurtosis_tolerance must be >= 0";
    return false;
  }
  if (!(min_kurtosis_gain >= 0.0)) {
    *error = "eva min_kurtosis_gain must be >= 0";
    return false;
  }
  return true;
}

// Eigen objects of one fixed size, so that compute() never reallocates.
struct EvaDeconvolver::LengthWorkspace {
  explicit LengthWorkspace(int L)
      : length(L),
        r(L, L),
        c(L, L),
        a(L, L),
        d(L, L),
        b(L),
        f(L),
        diag(L),
        subdiag(L - 1),
        hcoeffs(L - 1),
        llt(L),
        eig(L) {}
  int length;
  Eigen::MatrixXd r, c, a, d;
  Eigen::VectorXd b, f, diag, subdiag, hcoeffs;
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
};

EvaDeconvolver::EvaDeconvolver(size_t max_samples, int max_length)
    : max_samples_(max_samples), max_length_(max_length) {
  x_.assign(max_samples, 0.0);
  y_.assign(max_samples, 0.0);
  xf_.assign(max_samples, 0.0f);
  wf_.assign(max_samples, 0.0f);
  uf_.assign(2064, 0.0f);  // lag_products.h
  r_full_.assign(static_cast<size_t>(max_length) * max_length, 0.0);
  best_filter_.assign(max_length, 0.0);
  init_.assign(max_length, 0.0);
  candidate_.assign(max_length, 0.0);
}

EvaDeconvolver::~EvaDeconvolver() = default;

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// L = min, 2·min, 4·min, … while below max, then max.
int CandidateLengths(const EvaOptions& o, int* out, int cap) {
  int count = 0;
  for (int L = o.min_length; L < o.max_length && count < cap - 1; L *= 2) out[count++] = L;
  out[count++] = o.max_length;
  return count;
}

}  // namespace

void EvaDeconvolver::Prepare(const EvaOptions& options) {
  int lengths[32];
  const int count = CandidateLengths(options, lengths, 32);
  for (int k = 0; k < count; ++k) {
    bool have = false;
    for (const auto& ws : workspaces_) have = have || ws->length == lengths[k];
    if (!have) workspaces_.push_back(std::make_unique<LengthWorkspace>(lengths[k]));
  }
}

double EvaDeconvolver::FilterAndKurtosis(const double* xw, size_t m, const double* f, int L,
                                         EvaResult* result) {
  result->filter_multiply_adds += static_cast<double>(m) * L;
  double raw_sums[4];
  FirFilterWithSquares(xw, m, f, L, y_.data(), wf_.data(), raw_sums);  // y(t) = Σ_i f_i x(t−i)
  return KurtosisFromRawSums(raw_sums, m);
}

// Eigenvector of the symmetric tridiagonal T (ws.diag, ws.subdiag) for its extreme eigenvalue
// lambda (the largest when top, else the smallest; spread = the largest |eigenvalue|), into
// ws.b. T − σI with σ just beyond lambda is definite, so the Thomas algorithm needs no
// pivoting; two inverse iterations converge (the error shrinks by (σ − λ)/(gap to the next
// eigenvalue) ≈ 1e-9 per step).
void EvaDeconvolver::TridiagonalExtremeEigenvector(LengthWorkspace& ws, double lambda, bool top,
                                                   double spread) {
  const int L = ws.length;
  const double sigma = lambda + (top ? 1.0 : -1.0) * (1e-9 * spread + 1e-300);
  double* cp = ws.c.data();  // scratch: c is rebuilt every iteration
  double* bp = cp + L;
  ws.b.setOnes();
  for (int pass = 0; pass < 2; ++pass) {
    double m = ws.diag(0) - sigma;
    if (m == 0.0) m = 1e-300;  // only if σ − λ underflowed; keeps the solve finite
    cp[0] = L > 1 ? ws.subdiag(0) / m : 0.0;
    bp[0] = ws.b(0) / m;
    for (int k = 1; k < L; ++k) {
      m = ws.diag(k) - sigma - ws.subdiag(k - 1) * cp[k - 1];
      if (m == 0.0) m = 1e-300;
      cp[k] = k + 1 < L ? ws.subdiag(k) / m : 0.0;
      bp[k] = (ws.b(k) - ws.subdiag(k - 1) * bp[k - 1]) / m;
    }
    ws.b(L - 1) = bp[L - 1];
    for (int k = L - 2; k >= 0; --k) ws.b(k) = bp[k] - cp[k] * ws.b(k + 1);
    ws.b.normalize();
  }
}

double EvaDeconvolver::RunLength(LengthWorkspace& ws, const double* xw, size_t m,
                                 const EvaOptions& options, const double* init, double* best,
                                 EvaResult* result) {
  const int L = ws.length;
  const double inv_m = 1.0 / static_cast<double>(m);
  for (int i = 0; i < L; ++i)
    for (int j = 0; j < L; ++j) ws.r(i, j) = r_full_[i * max_length_ + j];
  // A tiny ridge keeps the Cholesky factor defined for a rank-deficient (e.g. band-limited)
  // input without changing any well-posed solution measurably.
  const double ridge = 1e-10 * ws.r.trace() / L + 1e-300;
  ws.r.diagonal().array() += ridge;
  ws.llt.compute(ws.r);

  for (int i = 0; i < L; ++i) ws.f(i) = init[i];
  double best_kurtosis = -1.0;
  bool y_is_current = false;  // y_ = f * x and its kurtosis has been compared
  for (int it = 0; it < options.max_iterations; ++it) {
    const double k = FilterAndKurtosis(xw, m, ws.f.data(), L, result);
    y_is_current = true;
    const double gain = (k - best_kurtosis) / k;
    y_is_best_ = k > best_kurtosis;
    if (y_is_best_) {
      best_kurtosis = k;
      std::copy(ws.f.data(), ws.f.data() + L, best);
    }
    // The kurtosis rises fast for a few iterations, then creeps: stop creeping.
    if (it >= 2 && gain < options.kurtosis_tolerance) break;
    // Cumulant matrix with the current output z = fᵀx_n as reference. Over the same samples
    // E[z x_i] = Σ_k f_k R_ki and E[z²] = fᵀ R f exactly, so they cost O(L²), not O(N·L)
    // (R without the ridge); z² in float (wf_) for the kernel below.
    const Eigen::Map<const RowMajorMatrix, 0, Eigen::OuterStride<>> r_exact(
        r_full_.data(), L, L, Eigen::OuterStride<>(max_length_));
    ws.b.noalias() = r_exact * ws.f;
    const double m2 = ws.f.dot(ws.b);
    // E[z² x_i x_j], the O(N·L²) part, in float (relative error ~1e-7, see lag_products.h).
    WeightedLagProductsFloat(xwf_, wf_.data(), m, L, uf_.data(), ws.d.data(), L);
    result->kernel_multiply_adds += static_cast<double>(m) * L * (L + 1) / 2;
    // Eigen is column-major and d is symmetric, so the row-major fill is the same matrix.
    ws.c.noalias() = ws.d * inv_m;
    ws.c.noalias() -= m2 * ws.r;
    ws.c.noalias() -= 2.0 * ws.b * ws.b.transpose();
    // C f = λ R f  →  A = G⁻¹ C G⁻ᵀ with R = G Gᵀ.
    ws.a = ws.c;
    ws.llt.matrixL().solveInPlace(ws.a);
    ws.llt.matrixU().template solveInPlace<Eigen::OnTheRight>(ws.a);
    // Symmetric eigenproblem of A without heap allocation (SelfAdjointEigenSolver::compute
    // allocates two temporaries) and without computing all L eigenvectors: Householder
    // tridiagonalisation A = Q T Qᵀ in place, the eigenvalues of T by implicit QR (O(L²)),
    // the one eigenvector needed by inverse iteration on T, v = Q·(that vector).
    const double scale = ws.a.cwiseAbs().maxCoeff();
    if (!(scale > 0.0) || !std::isfinite(scale)) break;
    ws.a /= scale;
    Eigen::internal::tridiagonalization_inplace(ws.a, ws.hcoeffs);
    ws.diag = ws.a.diagonal();
    ws.subdiag = ws.a.diagonal(-1);
    // Only the two extreme eigenvalues are needed; the full implicit QR is the fallback.
    double lambda_lo = 0.0, lambda_hi = 0.0;
    if (!TridiagonalExtremeEigenvalues(ws.diag.data(), ws.subdiag.data(), L, &lambda_lo,
                                       &lambda_hi)) {
      ws.eig.computeFromTridiagonal(ws.diag, ws.subdiag, Eigen::EigenvaluesOnly);
      if (ws.eig.info() != Eigen::Success) break;
      lambda_lo = ws.eig.eigenvalues()(0);  // ascending
      lambda_hi = ws.eig.eigenvalues()(L - 1);
    }
    const bool top = std::fabs(lambda_hi) >= std::fabs(lambda_lo);
    const double spread = std::max(std::fabs(lambda_lo), std::fabs(lambda_hi));
    TridiagonalExtremeEigenvector(ws, top ? lambda_hi : lambda_lo, top, spread);
    for (int i = L - 2; i >= 0; --i) {
      // H_i = I − h_i u uᵀ, u = [1, a(i+2…L−1, i)] on rows i+1…L−1.
      const int len = L - i - 2;
      double dot = ws.b(i + 1) + ws.a.col(i).tail(len).dot(ws.b.tail(len));
      dot *= ws.hcoeffs(i);
      ws.b(i + 1) -= dot;
      ws.b.tail(len) -= dot * ws.a.col(i).tail(len);
    }
    ws.llt.matrixU().solveInPlace(ws.b);  // f = G⁻ᵀ v
    const double norm = ws.b.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) break;
    ws.b /= norm;
    int argmax = 0;
    for (int i = 1; i < L; ++i)
      if (std::fabs(ws.b(i)) > std::fabs(ws.b(argmax))) argmax = i;
    if (ws.b(argmax) < 0) ws.b = -ws.b;
    const double change = 1.0 - std::fabs(ws.b.dot(ws.f) / ws.f.norm());
    ws.f = ws.b;
    y_is_current = false;
    ++result->iterations;
    if (change < options.tolerance) break;
  }
  // The last update's filter, unless the loop stopped before changing f (then it was just
  // applied and compared).
  if (!y_is_current) {
    const double k = FilterAndKurtosis(xw, m, ws.f.data(), L, result);
    y_is_best_ = k > best_kurtosis;
    if (y_is_best_) {
      best_kurtosis = k;
      std::copy(ws.f.data(), ws.f.data() + L, best);
    }
  }
  return best_kurtosis;
}

size_t EvaDeconvolver::Run(const double* x, size_t n, const EvaOptions& options, double* y,
                           EvaResult* result) {
  Prepare(options);
  const int lmax = std::min(options.max_length, max_length_);
  n = std::min(n, max_samples_);
  *result = EvaResult();
  if (n < 4 * static_cast<size_t>(lmax)) return 0;
  std::copy(x, x + n, x_.begin());
  RemoveMean(x_.data(), n);
  // All lengths are compared on the same M output samples: t = lmax−1 … n−1.
  const size_t n0 = static_cast<size_t>(lmax - 1);
  const double* xw = x_.data() + n0;
  for (size_t t = 0; t < n; ++t) xf_[t] = static_cast<float>(x_[t]);
  xwf_ = xf_.data() + n0;
  const size_t m = n - n0;
  const double inv_m = 1.0 / static_cast<double>(m);

  // R for lmax by exact sliding sums: with S(i, d) = Σ_t x(t−i) x(t−i−d),
  // S(i+1, d) = S(i, d) + x(−1−i) x(−1−i−d) − x(m−1−i) x(m−1−i−d).
  for (int d = 0; d < lmax; ++d) {
    double s = Dot(xw, xw - d, m);
    for (int i = 0; i + d < lmax; ++i) {
      r_full_[i * max_length_ + i + d] = s * inv_m;
      r_full_[(i + d) * max_length_ + i] = s * inv_m;
      if (i + 1 + d >= lmax) break;  // the next S would reach before x[0]
      const long a = -1 - i, e = static_cast<long>(m) - 1 - i;
      s += xw[a] * xw[a - d] - xw[e] * xw[e - d];
    }
  }

  int lengths[32];
  EvaOptions o = options;
  o.max_length = lmax;
  const int count = CandidateLengths(o, lengths, 32);
  double best_kurtosis = -1.0;
  int best_length = 0;
  int prev_length = 0;
  // Whether y_ holds the output of the chosen filter (see the end).
  bool y_is_chosen = false;
  for (int c = 0; c < count; ++c) {
    const int L = lengths[c];
    LengthWorkspace* ws = nullptr;
    for (auto& w : workspaces_)
      if (w->length == L) ws = w.get();
    // Start: the previous length's best filter centred in the longer one, or a centred spike.
    std::fill(init_.begin(), init_.begin() + L, 0.0);
    if (prev_length == 0) {
      init_[L / 2] = 1.0;
    } else {
      const int shift = (L - prev_length) / 2;
      for (int i = 0; i < prev_length; ++i) init_[shift + i] = best_filter_[i];
    }
    const double k = RunLength(*ws, xw, m, options, init_.data(), candidate_.data(), result);
    const bool better = best_length == 0 || k > best_kurtosis * (1.0 + options.min_kurtosis_gain);
    y_is_chosen = better && y_is_best_;
    if (!better) break;
    best_kurtosis = k;
    best_length = L;
    std::copy(candidate_.begin(), candidate_.begin() + L, best_filter_.begin());
    std::fill(best_filter_.begin() + L, best_filter_.end(), 0.0);
    prev_length = L;
  }
  // The chosen filter's output: when the last filter applied (at the last length run) was the
  // chosen one, y_ already holds FirFilter's output for exactly these taps and samples.
  if (y_is_chosen) {
    std::copy(y_.begin(), y_.begin() + m, y);
  } else {
    FirFilter(xw, m, best_filter_.data(), best_length, y);
    result->filter_multiply_adds += static_cast<double>(m) * best_length;
  }
  result->length = best_length;
  result->kurtosis = best_kurtosis;
  result->output_offset = n0;
  return m;
}

}  // namespace bdx
