// Bisection for the point where an increasing function reaches a target: the load zone's shaft
// approach (load_distribution.h) and the preloaded contact angle (axial_preload.h) both solve
// "force(x) = load" for a force monotone in x.
#ifndef BEARINGDX_ENGINE_SIM_BISECT_H_
#define BEARINGDX_ENGINE_SIM_BISECT_H_

#include <cmath>

namespace bdx {

// f increasing on [lo, hi] with f(lo) ≤ target ≤ f(hi) (outside that, the nearer end). Halves
// the bracket until hi − lo ≤ abs_tol + rel_tol·|hi| or max_iterations halvings, and returns
// its midpoint.
template <typename F>
double BisectIncreasing(F f, double target, double lo, double hi, double abs_tol, double rel_tol,
                        int max_iterations = 200) {
  for (int i = 0; i < max_iterations && hi - lo > abs_tol + rel_tol * std::abs(hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_BISECT_H_
