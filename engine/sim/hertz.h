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
  // Contact ellipse semi-axes under load Q: a = across · Q^(1/3) across the rolling direction
  // (the major axis), b = along · Q^(1/3) along it, m/N^(1/3) (HertzContactEllipse).
  double across_semi_axis_m_n13 = 0;
  double along_semi_axis_m_n13 = 0;
};

// Semi-axes of the contact ellipse under load_n (Harris; Hamrock–Brewe):
//   a = (6 κ² 𝓔 Q R / (π E'))^(1/3),  b = (6 𝓔 Q R / (π κ E'))^(1/3),
// 1/R = Σρ, E' = E/(1 − ν²), κ = a/b and 𝓔 as in formulas.md.
struct ContactEllipse {
  double across_m = 0;  // a, across the rolling direction
  double along_m = 0;   // b, along it
};
ContactEllipse HertzContactEllipse(const HertzContact& contact, double load_n);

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
