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

// The 2-D pit against the contact ellipse (SimulatorOptions::pit_contact_ellipse). The contact
// loses its support over the fraction f(x; a, b, l, w) of its area; the rest of the ellipse,
// taken as a contact of stiffness (1 − f) K, carries the ball: at the approach δ the contact
// would have without the pit it gives (1 − f) K δ^1.5 = K (δ − g)^1.5, so the pit acts as the
// extra clearance
//   g = min(SlotPitGap(x), δ (1 − (1 − f)^(2/3))),
// never more than the drop the pit's rolling-direction edges allow. The ball sinks toward the
// pit as the force on the remaining area builds up, instead of falling by the pit's
// geometric drop. Limits: a pit larger than the ellipse in both directions gives f = 1 once
// the ellipse is inside it — no support, the slot's drop, with a de-stressing ramp over ≈ 2b
// at entry and a re-stressing one at exit instead of the slot's kink; a pit much smaller than
// the contact gives f → 0 and g ≈ (2/3) f δ (the rims carry the ball). approach_m = δ ≥ 0.
inline double EllipsePitGap(DefectProfile profile, double x, double half_length_m,
                            double half_width_m, double h, double rx, double across_semi_m,
                            double along_semi_m, double approach_m) {
  const double slot = SlotPitGap(profile, x, half_length_m, h, rx);
  if (slot <= 0) return 0;
  const double f =
      EllipseOverPitFraction(x, across_semi_m, along_semi_m, 2 * half_length_m, 2 * half_width_m);
  if (f >= 1) return slot;
  const double remaining = std::cbrt((1 - f) * (1 - f));  // (1 − f)^(2/3)
  return std::min(slot, approach_m * (1 - remaining));
}

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_DEFECT_GEOMETRY_H_
