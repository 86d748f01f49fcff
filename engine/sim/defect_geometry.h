// Geometry of a local defect under a Hertz contact (DESIGN §1.1, issue 12): the extra
// clearance a pit opens under a ball, as pure functions the integrator (SimulationState,
// defect_geometry.cc) and the tests share.
//
// Coordinates at the contact: x along the rolling direction from the pit's centre, y across
// it from the groove's bottom (the pit is centred on it). The loaded contact is an ellipse
// with semi-axes a across (the long one: the groove is nearly conforming) and b along; for
// the 6205 under its rotor weight 2a ≈ 0.6–0.8 mm, 2b ≈ 0.07–0.09 mm (hertz.h,
// HertzContactEllipse).
#ifndef BEARINGDX_ENGINE_SIM_DEFECT_GEOMETRY_H_
#define BEARINGDX_ENGINE_SIM_DEFECT_GEOMETRY_H_

#include <algorithm>
#include <cmath>

#include "engine/sim/simulator_options.h"

namespace bdx {

// The 1-D slot across the whole groove (the model without pit_contact_ellipse): extra
// clearance under a contact at x (m) from the centre of a pit of half length half_length_m
// and depth h (m); rx the contact's effective radius in the rolling direction.
// kCurvatureLimited: min(h, e²/(2 R_x)), e the distance to the nearer edge;
// kInstantaneous: h while over the pit.
inline double SlotPitGap(DefectProfile profile, double x, double half_length_m, double h,
                         double rx) {
  const double e = half_length_m - std::abs(x);  // distance to the nearer edge
  if (e <= 0) return 0;
  if (profile == DefectProfile::kInstantaneous) return h;
  return std::min(h, e * e / (2 * rx));
}

// Fraction of the area of the contact ellipse (semi-axes across_semi_m, along_semi_m,
// centred at x_m along the rolling direction from the pit's centre) that lies over a
// rectangular pit (pit_length_m along, pit_width_m across, centred across), in [0, 1].
// Closed form: in u = x/b, v = y/a the ellipse is the unit disc and the pit the rectangle
// |u − u_c| ≤ L, |v| ≤ V; the area is 2 ∫ min(√(1 − u²), V) du over the overlap in u.
double EllipseOverPitFraction(double x_m, double across_semi_m, double along_semi_m,
                              double pit_length_m, double pit_width_m);

// The 2-D pit against the contact ellipse (SimulatorOptions::pit_contact_ellipse): the slot's
// drop weighted by the fraction of the contact over the pit,
//   g = f(x; a, b, l, w) · SlotPitGap(x).
// The contact loses its support over the fraction f of its area and the ball sinks by that
// share of the drop the pit's rolling-direction edges allow. Limits: a pit larger than the
// ellipse in both directions gives f = 1 once the ellipse is inside it — the slot's drop,
// with a de-stressing ramp over ≈ 2b at entry and a re-stressing one at exit instead of the
// slot's kink; a pit much smaller than the contact gives f → 0 and no drop (the rims carry
// the ball).
inline double EllipsePitGap(DefectProfile profile, double x, double half_length_m,
                            double half_width_m, double h, double rx, double across_semi_m,
                            double along_semi_m) {
  const double slot = SlotPitGap(profile, x, half_length_m, h, rx);
  if (slot <= 0) return 0;
  return slot * EllipseOverPitFraction(x, across_semi_m, along_semi_m, 2 * half_length_m,
                                       2 * half_width_m);
}

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_DEFECT_GEOMETRY_H_
