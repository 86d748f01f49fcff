#include "engine/sim/axial_preload.h"

#include <cmath>
#include <string>

#include "engine/sim/bisect.h"

namespace bdx {

double MotorAxialPreloadN(const BearingGeometry& bearing) {
  return kMotorAxialPreloadNPerBoreMm * bearing.bore_mm;
}

Status SolveAxialPreload(int num_balls, double k, double a, double pd, double fa,
                         AxialPreloadContact* out) {
  if (num_balls < 3) return Status::InvalidArgument("num_balls must be >= 3");
  if (!(k > 0 && std::isfinite(k))) return Status::InvalidArgument("stiffness must be > 0");
  if (!(a > 0 && std::isfinite(a)))
    return Status::InvalidArgument("groove centre distance must be > 0");
  if (!(pd >= 0 && pd < 2 * a))
    return Status::InvalidArgument("diametral clearance must be in [0, 2 A)");
  if (!(fa > 0 && std::isfinite(fa))) return Status::InvalidArgument("axial force must be > 0");
  const double cos0 = 1 - pd / (2 * a);
  const double alpha0 = std::acos(cos0);
  // F_a(α) grows monotonically from 0 at α₀ to infinity at π/2.
  auto force = [&](double alpha) {
    const double stretch = cos0 / std::cos(alpha) - 1;
    return num_balls * k * std::pow(a * stretch, 1.5) * std::sin(alpha);
  };
  const double alpha = BisectIncreasing(force, fa, alpha0, M_PI / 2, 1e-15, 0);
  const double q = fa / (num_balls * std::sin(alpha));
  out->contact_angle_rad = alpha;
  out->ball_load_n = q;
  out->equivalent_clearance_m = -2 * std::pow(q * std::cos(alpha) / k, 2.0 / 3.0);
  return Status::Ok();
}

}  // namespace bdx
