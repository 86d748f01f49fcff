// Defect geometry (simulator_options.h, DefectProfile): the extra clearance a local defect
// opens under a contact, per integration step. Part of SimulationState (bearing_model.h).
#include <algorithm>
#include <cmath>

#include "engine/sim/bearing_model.h"

namespace bdx {
namespace {

// Extra clearance under a contact at distance x (m, along the rolling surface) from the
// centre of a pit of half width a and depth h; rx is the contact's effective radius in the
// rolling direction.
inline double PitGap(DefectProfile profile, double x, double a, double h, double rx) {
  const double e = a - std::abs(x);  // distance to the nearer edge
  if (e <= 0) return 0;
  if (profile == DefectProfile::kInstantaneous) return h;
  return std::min(h, e * e / (2 * rx));
}

}  // namespace

void SimulationState::UpdateDefectAngles() {
  const BearingModel& m = model_;
  const double t = time_s();
  for (size_t k = 0; k < m.defects_.size(); ++k) {
    const BearingModel::Defect& d = m.defects_[k];
    // Outer pits stand still, inner pits turn with the shaft; ball pits are tracked by
    // their spin phase instead (ball 0 only).
    const double angle =
        d.location == Location::kInnerRace ? d.angle_rad + m.omega_ * t : d.angle_rad;
    defect_cos_[k] = std::cos(angle);
    defect_sin_[k] = std::sin(angle);
  }
}

void SimulationState::ExtraGaps(int ball, double theta, double c, double s, double* extra_in,
                                double* extra_out) const {
  const BearingModel& m = model_;
  for (size_t k = 0; k < m.defects_.size(); ++k) {
    const BearingModel::Defect& d = m.defects_[k];
    switch (d.location) {
      case Location::kOuterRace:
      case Location::kInnerRace: {
        // cos(θ − θ_pit) from the cached trig: the exact angle is needed only near the pit.
        if (c * defect_cos_[k] + s * defect_sin_[k] < d.cos_reach) break;
        const double pit = std::atan2(defect_sin_[k], defect_cos_[k]);
        const bool outer = d.location == Location::kOuterRace;
        const double x =
            (outer ? m.outer_race_r_ : m.inner_race_r_) * std::remainder(theta - pit, 2 * M_PI);
        const double gap = PitGap(m.options_.defect_profile, x, d.half_width_m, d.depth_m,
                                  outer ? m.hertz_.outer.rx_m : m.hertz_.inner.rx_m);
        (outer ? *extra_out : *extra_in) += gap;
        break;
      }
      case Location::kBall: {
        if (ball != 0) break;  // the defective ball is ball 0
        const double spin =
            std::remainder(d.angle_rad + m.omega_spin_ * m.CageTime(time_s()), 2 * M_PI);
        const double rb = 0.5 * m.ball_d_;
        // Facing the outer race at spin 0, the inner race half a turn later: 2 × BSF.
        *extra_out += PitGap(m.options_.defect_profile, rb * spin, d.half_width_m, d.depth_m,
                             m.hertz_.outer.rx_m);
        const double back = std::remainder(spin - M_PI, 2 * M_PI);
        *extra_in += PitGap(m.options_.defect_profile, rb * back, d.half_width_m, d.depth_m,
                            m.hertz_.inner.rx_m);
        break;
      }
      default:
        break;
    }
  }
}

}  // namespace bdx
