#include "engine/sim/hertz.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace bdx {
namespace {

// inv_rx, inv_ry: curvature sums (1/m) in the rolling and transverse planes.
HertzContact MakeContact(double inv_rx, double inv_ry, double e_prime) {
  HertzContact c;
  c.rx_m = 1.0 / inv_rx;
  c.ry_m = 1.0 / inv_ry;
  c.curvature_sum_1_m = inv_rx + inv_ry;
  c.curvature_difference = std::abs(inv_rx - inv_ry) / c.curvature_sum_1_m;
  // Hamrock–Brewe: valid for R_y ≥ R_x (the groove is more conforming than the rolling
  // direction), which holds for every deep-groove bearing with f < 1.
  const double ratio = c.ry_m / c.rx_m;
  c.ellipticity = 1.0339 * std::pow(ratio, 0.636);
  const double ell_e = 1.0003 + 0.5968 / ratio;            // complete elliptic integral 𝓔
  const double ell_f = 1.5277 + 0.6023 * std::log(ratio);  // complete elliptic integral 𝓕
  c.deflection_coefficient =
      2.0 * ell_f / M_PI * std::cbrt(M_PI / (2.0 * c.ellipticity * c.ellipticity * ell_e));
  c.stiffness_n_m15 = 2.0 * std::sqrt(2.0) / 3.0 * e_prime / std::sqrt(c.curvature_sum_1_m) /
                      std::pow(c.deflection_coefficient, 1.5);
  const double k = c.ellipticity, r = 1.0 / c.curvature_sum_1_m;
  c.across_semi_axis_m_n13 = std::cbrt(6 * k * k * ell_e * r / (M_PI * e_prime));
  c.along_semi_axis_m_n13 = std::cbrt(6 * ell_e * r / (M_PI * k * e_prime));
  return c;
}

}  // namespace

ContactEllipse HertzContactEllipse(const HertzContact& contact, double load_n) {
  const double q13 = std::cbrt(std::max(load_n, 0.0));
  return {contact.across_semi_axis_m_n13 * q13, contact.along_semi_axis_m_n13 * q13};
}

Status ComputeHertzStiffness(const BearingGeometry& bearing, double inner_conformity,
                             double outer_conformity, double youngs_modulus_pa,
                             double poisson_ratio, HertzStiffness* out) {
  std::string err;
  if (!bearing.IsValid(&err)) return Status::InvalidArgument("bearing: " + err);
  if (bearing.contact_angle_rad != 0)
    return Status::InvalidArgument("bearing.contact_angle_rad must be 0 for the radial model");
  if (!(inner_conformity > 0.5 && inner_conformity < 1))
    return Status::InvalidArgument("inner_conformity must be in (0.5, 1)");
  if (!(outer_conformity > 0.5 && outer_conformity < 1))
    return Status::InvalidArgument("outer_conformity must be in (0.5, 1)");
  if (!(youngs_modulus_pa > 0)) return Status::InvalidArgument("youngs_modulus_pa must be > 0");
  if (!(poisson_ratio >= 0 && poisson_ratio < 0.5))
    return Status::InvalidArgument("poisson_ratio must be in [0, 0.5)");

  const double d = bearing.ball_diameter_mm * 1e-3;
  const double dp = bearing.pitch_diameter_mm * 1e-3;
  // Two bodies of one material: 1/E' = 2 (1 − ν²)/E, and Harris' K uses E' = E/(1 − ν²)
  // with the factor 2√2/3 (formulas.md, paper eq. 5–6).
  const double e_prime = youngs_modulus_pa / (1.0 - poisson_ratio * poisson_ratio);
  // Inner race: ball convex, race convex in the rolling plane, concave groove across it.
  out->inner =
      MakeContact(2.0 / d + 2.0 / (dp - d), 2.0 / d - 1.0 / (inner_conformity * d), e_prime);
  // Outer race: concave in both planes.
  out->outer =
      MakeContact(2.0 / d - 2.0 / (dp + d), 2.0 / d - 1.0 / (outer_conformity * d), e_prime);
  out->series_n_m15 = std::pow(std::pow(out->inner.stiffness_n_m15, -2.0 / 3.0) +
                                   std::pow(out->outer.stiffness_n_m15, -2.0 / 3.0),
                               -1.5);
  return Status::Ok();
}

}  // namespace bdx
