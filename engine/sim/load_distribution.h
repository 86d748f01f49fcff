// Static load distribution of a radially loaded ball bearing with rigid rings: the
// equilibrium of the simulator's own contact law (Newton on the shaft displacement) and the
// classical continuous result of Stribeck / Harris ch. 7 (reference/formulas.md) to check it
// against. The simulator also starts from this equilibrium.
#ifndef BEARINGDX_ENGINE_SIM_LOAD_DISTRIBUTION_H_
#define BEARINGDX_ENGINE_SIM_LOAD_DISTRIBUTION_H_

#include <vector>

#include "engine/core/status.h"

namespace bdx {

struct StaticBearing {
  int num_balls = 9;
  double stiffness_n_m15 = 9e9;      // ball line (inner + outer in series), N/m^1.5
  double diametral_clearance_m = 0;  // P_d, m; negative = an interference (preload)
  // Angle of ball 0 from the load direction, rad; ball j at ψ_j = this + 2πj/Z.
  double ball0_angle_rad = 0;
};

struct StaticSolution {
  double shaft_along_load_m = 0;       // δ_r, shaft displacement along the load
  double shaft_across_load_m = 0;      // perpendicular (non-zero when the balls are asymmetric)
  std::vector<double> ball_angle_rad;  // ψ_j from the load direction
  std::vector<double> ball_load_n;     // Q_j ≥ 0
  int iterations = 0;
};

// Solves Σ_j K (δ_j)_+^1.5 e_j = F e_load with δ_j = u·e_j − P_d/2 for the shaft displacement u.
Status SolveStaticLoadDistribution(const StaticBearing& bearing, double radial_load_n,
                                   StaticSolution* out);

// J_r(ε) = (1/2π) ∫_{−ψ_l}^{ψ_l} [1 − (1 − cos ψ)/(2ε)]^1.5 cos ψ dψ, ε > 0.
double RadialLoadIntegral(double epsilon);

struct ContinuousLoadZone {
  double shaft_along_load_m = 0;  // δ_r
  double epsilon = 0;             // load-zone parameter ε
  double half_angle_rad = 0;      // ψ_l = arccos(P_d / (2 δ_r)) (π/2 at zero clearance)
  double max_ball_load_n = 0;     // Q_max = K (δ_r − P_d/2)^1.5
};

// Harris' continuous solution of F_r = Z Q_max J_r(ε) (bisection on δ_r).
Status SolveContinuousLoadZone(int num_balls, double stiffness_n_m15, double diametral_clearance_m,
                               double radial_load_n, ContinuousLoadZone* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_LOAD_DISTRIBUTION_H_
