#include "engine/dsp/kaiser.h"

#include <cmath>

namespace bdx {

double BesselI0(double x) {
  double sum = 1.0, term = 1.0;
  const double q = x * x / 4.0;
  for (int k = 1; k < 200; ++k) {
    term *= q / (static_cast<double>(k) * k);
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return sum;
}

double KaiserBeta(double a) {
  if (a > 50.0) return 0.1102 * (a - 8.7);
  if (a >= 21.0) return 0.5842 * std::pow(a - 21.0, 0.4) + 0.07886 * (a - 21.0);
  return 0.0;  // below 21 dB the rectangular window already does
}

double KaiserWindow(double u, double beta, double i0_beta) {
  if (!(std::fabs(u) < 1.0)) return 0.0;
  return BesselI0(beta * std::sqrt(1.0 - u * u)) / i0_beta;
}

}  // namespace bdx
