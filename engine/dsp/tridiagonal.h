// The two extreme eigenvalues of a symmetric tridiagonal matrix, without the full spectrum.
// EVA needs only the eigenvector of the eigenvalue of largest magnitude; the implicit QR that
// finds all L eigenvalues cost it ~0.45 ms a CWRU window (L ≤ 64, ~17 iterations), this
// ~30× less.
#ifndef BEARINGDX_ENGINE_DSP_TRIDIAGONAL_H_
#define BEARINGDX_ENGINE_DSP_TRIDIAGONAL_H_

namespace bdx {

// Smallest (*lo) and largest (*hi) eigenvalue of the n×n symmetric tridiagonal matrix with
// diagonal diag[0 … n−1] and off-diagonal subdiag[0 … n−2]. Laguerre's iteration on the
// characteristic polynomial, evaluated through the pivots of T − σI (LDLᵀ, so no overflow),
// from the Gershgorin bounds: for a polynomial with only real roots it converges
// monotonically to the outermost root from outside, cubically for a simple root.
// Returns false (and leaves *lo, *hi unspecified) when a value is not finite or an iteration
// does not converge within 60 steps; callers fall back to a full eigensolver.
bool TridiagonalExtremeEigenvalues(const double* diag, const double* subdiag, int n, double* lo,
                                   double* hi);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_TRIDIAGONAL_H_
