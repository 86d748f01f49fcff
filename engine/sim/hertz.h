// Hertz point-contact stiffness of a ball on its raceways from geometry and material
// (paper eq. 5–6; Harris, Rolling Bearing Analysis; Hamrock–Brewe ellipse approximations,
// reference/formulas.md).
#ifndef BEARINGDX_ENGINE_SIM_HERTZ_H_
#define BEARINGDX_ENGINE_SIM_HERTZ_H_

#include "engine/core/bearing.h"
#include "engine/core/status.h"

namespace bdx {

// One ball–race contact.
struct HertzContact {
  double curvature_sum_1_m = 0;       // Σρ
  double curvature_difference = 0;    // F(ρ)
  double rx_m = 0;                    // effective radius in the rolling direction
  double ry_m = 0;                    // effective radius across the groove
  double ellipticity = 0;             // κ = a/b
  double deflection_coefficient = 0;  // δ* (the paper's μ*)
  double stiffness_n_m15 = 0;         // K in Q = K δ^1.5, N/m^1.5
};

struct HertzStiffness {
  HertzContact inner;
  HertzContact outer;
  // Inner and outer contacts in series: [K_i^(-2/3) + K_o^(-2/3)]^(-3/2), N/m^1.5.
  double series_n_m15 = 0;
};

// Contact angle must be 0 (radial deep-groove contact); conformities f = r_groove / d in
// (0.5, 1). E in Pa; ν in [0, 0.5).
Status ComputeHertzStiffness(const BearingGeometry& bearing, double inner_conformity,
                             double outer_conformity, double youngs_modulus_pa,
                             double poisson_ratio, HertzStiffness* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_HERTZ_H_
