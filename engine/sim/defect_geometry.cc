// Defect geometry (simulator_options.h, DefectProfile): the extra clearance a local defect
// opens under a contact, per integration step. Part of SimulationState (bearing_model.h).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/sim/bearing_model.h"

namespace bdx {
namespace {

constexpr double kTwoPi = 2 * M_PI;
constexpr double kInvTwoPi = 1 / kTwoPi;

// a − 2πk in [0, 2π) (a within ±2⁶² rad), without libm.
inline double WrapTwoPi(double a) {
  double r = a - kTwoPi * static_cast<double>(static_cast<int64_t>(a * kInvTwoPi));
  if (r < 0) r += kTwoPi;
  return r >= kTwoPi ? r - kTwoPi : r;
}

// a − 2πk in [−π, π).
inline double WrapPi(double a) {
  const double r = WrapTwoPi(a + M_PI) - M_PI;
  return r;
}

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

void SimulationState::Turning::Set(double a) {
  angle = a;
  c = std::cos(a);
  s = std::sin(a);
}

void SimulationState::Turning::Advance(double a) {
  const double d = a - angle, d2 = d * d;
  if (!(std::abs(d) <= 1e-3)) return Set(a);
  const double cd = 1 - d2 * (0.5 - d2 * (1.0 / 24));
  const double sd = d * (1 - d2 * (1.0 / 6 - d2 * (1.0 / 120)));
  const double nc = c * cd - s * sd;
  s = s * cd + c * sd;
  c = nc;
  angle = a;
}

void SimulationState::UpdateAngles() {
  const BearingModel& m = model_;
  const double t = time_s();
  const double cage_t = m.CageTime(t);
  const double cage = m.cage_angle0_ + m.omega_c_ * cage_t;
  if (step_ % kExactEvery == 0) {
    shaft_.Set(m.omega_ * t);
    cage_.Set(cage);
  } else {
    shaft_.Advance(m.omega_ * t);
    cage_.Advance(cage);
  }
  cage_wrapped_ = WrapTwoPi(cage);
  for (size_t k = 0; k < m.defects_.size(); ++k) {
    const BearingModel::Defect& d = m.defects_[k];
    switch (d.location) {
      case Location::kInnerRace:  // turns with the shaft: the shaft's rotation of angle_rad
        defect_cos_[k] = shaft_.c * d.cos0 - shaft_.s * d.sin0;
        defect_sin_[k] = shaft_.s * d.cos0 + shaft_.c * d.sin0;
        defect_angle_[k] = d.angle_rad + shaft_.angle;
        break;
      case Location::kBall:  // spin phase of ball 0
        defect_angle_[k] = WrapPi(d.angle_rad + m.omega_spin_ * cage_t);
        break;
      default:  // outer: stands still
        defect_cos_[k] = d.cos0;
        defect_sin_[k] = d.sin0;
        defect_angle_[k] = d.angle_rad;
        break;
    }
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
        const bool outer = d.location == Location::kOuterRace;
        const double x =
            (outer ? m.outer_race_r_ : m.inner_race_r_) * WrapPi(theta - defect_angle_[k]);
        const double gap = PitGap(m.options_.defect_profile, x, d.half_width_m, d.depth_m,
                                  outer ? m.hertz_.outer.rx_m : m.hertz_.inner.rx_m);
        (outer ? *extra_out : *extra_in) += gap;
        break;
      }
      case Location::kBall: {
        if (ball != 0) break;  // the defective ball is ball 0
        const double spin = defect_angle_[k];
        const double rb = 0.5 * m.ball_d_;
        // Facing the outer race at spin 0, the inner race half a turn later: 2 × BSF.
        *extra_out += PitGap(m.options_.defect_profile, rb * spin, d.half_width_m, d.depth_m,
                             m.hertz_.outer.rx_m);
        const double back = spin < 0 ? spin + M_PI : spin - M_PI;  // in [−π, π)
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
