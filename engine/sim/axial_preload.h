// An axial preload of a deep-groove ball bearing (a wave spring in an electric motor's end
// bell) and its equivalent in the simulator's planar contact model.
//
// Under an axial force F_a every ball is loaded, at a contact angle α that the force opens
// from the free angle α₀ (Harris, Rolling Bearing Analysis, §6.4 and ch. 7):
//   cos α₀ = 1 − P_d / (2A),  A = (f_i + f_o − 1) D_b  (distance of the groove centres),
//   F_a = Z K A^1.5 (cos α₀ / cos α − 1)^1.5 sin α,   Q = F_a / (Z sin α),
// K the inner and outer Hertz contacts in series. The planar model has no axial degree of
// freedom; it carries the preload as a radial interference that gives each ball the radial
// component Q cos α of that load at the centred shaft: P_d,eq = −2 (Q cos α / K)^(2/3).
// With it, the radial load zone spans the whole circle, as it does in a preloaded bearing.
// Neglected: the contact angle's own effect on the kinematics (cos α ≈ 0.98 at 11°) and on
// the Hertz curvatures.
#ifndef BEARINGDX_ENGINE_SIM_AXIAL_PRELOAD_H_
#define BEARINGDX_ENGINE_SIM_AXIAL_PRELOAD_H_

#include "engine/core/bearing.h"
#include "engine/core/status.h"

namespace bdx {

// SKF's guide for deep-groove ball bearings in electric motors (SKF Rolling bearings
// catalogue, "Preloading with springs"): an axial preload F = k d, d the bore in mm, k = 0.005
// to 0.01 kN/mm. The middle of that range, N per mm of bore: 187.5 N for a 25-mm bore.
inline constexpr double kMotorAxialPreloadNPerBoreMm = 7.5;
// That guide's preload for `bearing`, N.
double MotorAxialPreloadN(const BearingGeometry& bearing);

struct AxialPreloadContact {
  double contact_angle_rad = 0;  // α under the preload
  double ball_load_n = 0;        // Q, each ball's normal load
  // The planar model's equivalent diametral clearance, m (negative: an interference).
  double equivalent_clearance_m = 0;
};

// Solves the equations above for α (bisection on α in (α₀, π/2)). groove_distance_m = A;
// stiffness_n_m15 = K; diametral_clearance_m = P_d ≥ 0. InvalidArgument for a non-positive
// force, ball count below 3, or a non-positive A or K.
Status SolveAxialPreload(int num_balls, double stiffness_n_m15, double groove_distance_m,
                         double diametral_clearance_m, double axial_force_n,
                         AxialPreloadContact* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_AXIAL_PRELOAD_H_
