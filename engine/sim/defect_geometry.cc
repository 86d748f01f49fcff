// Defect geometry (simulator_options.h, DefectProfile): the extra clearance a local defect
// opens under a contact, per integration step. Part of SimulationState (bearing_model.h).
#include "engine/sim/defect_geometry.h"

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

// ∫ √(1 − u²) du = (u √(1 − u²) + asin u) / 2, u ∈ [−1, 1].
inline double HalfDiscArea(double u) {
  return 0.5 * (u * std::sqrt(std::max(0.0, 1 - u * u)) + std::asin(u));
}

}  // namespace

double EllipseOverPitFraction(double x_m, double across_semi_m, double along_semi_m,
                              double pit_length_m, double pit_width_m) {
  if (!(across_semi_m > 0 && along_semi_m > 0 && pit_length_m > 0 && pit_width_m > 0)) return 0;
  const double uc = x_m / along_semi_m, half_l = 0.5 * pit_length_m / along_semi_m;
  const double v = 0.5 * pit_width_m / across_semi_m;
  const double u1 = std::max(-1.0, uc - half_l), u2 = std::min(1.0, uc + half_l);
  if (!(u2 > u1)) return 0;
  // G(u) = ∫₀ᵘ min(√(1 − t²), V) dt (odd): V up to |u| = u*, the disc's edge beyond.
  const double u_star = v < 1 ? std::sqrt(1 - v * v) : 0;
  auto g = [&](double u) {
    const double au = std::abs(u);
    const double r = au <= u_star ? v * au : v * u_star + HalfDiscArea(au) - HalfDiscArea(u_star);
    return u < 0 ? -r : r;
  };
  return std::clamp(2 / M_PI * (g(u2) - g(u1)), 0.0, 1.0);
}

void SimulationState::Turning::Set(double a) {
  angle = a;
  c = std::cos(a);
  s = std::sin(a);
}

void SimulationState::Turning::Advance(double a) {
  const double d = a - angle, d2 = d * d;
  if (!(std::abs(d) <= 1e-3)) {  // a fast shaft on a long step: exact
    Set(a);
    return;
  }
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

void SimulationState::DefectGaps() {
  const BearingModel& m = model_;
  const DefectProfile profile = m.options_.defect_profile;
  const bool ellipse = m.options_.pit_contact_ellipse;
  const int z = m.z_;
  std::fill(extra_in_.begin(), extra_in_.end(), 0.0);
  std::fill(extra_out_.begin(), extra_out_.end(), 0.0);
  // Extra clearance of defect d at x along the rolling direction under the inner or outer
  // contact, whose approach without the pit is `approach` (sizes its Hertz ellipse).
  auto gap = [&](const BearingModel::Defect& d, double x, bool outer, double approach) {
    const HertzContact& h = outer ? m.hertz_.outer : m.hertz_.inner;
    if (!ellipse) return SlotPitGap(profile, x, d.half_width_m, d.depth_m, h.rx_m);
    if (!(approach > 0)) return 0.0;  // open contact: the clearance does not matter
    // Q^(1/3) = K^(1/3) √δ, so the semi-axes grow as √δ.
    const double root = std::sqrt(approach);
    const int side = outer ? 1 : 0;
    return EllipsePitGap(profile, x, d.half_width_m, d.half_across_m, d.depth_m, h.rx_m,
                         m.ellipse_across_per_root_m_[side] * root,
                         m.ellipse_along_per_root_m_[side] * root, approach);
  };
  for (size_t k = 0; k < m.defects_.size(); ++k) {
    const BearingModel::Defect& d = m.defects_[k];
    switch (d.location) {
      case Location::kOuterRace:
      case Location::kInnerRace: {
        const bool outer = d.location == Location::kOuterRace;
        const double race_r = outer ? m.outer_race_r_ : m.inner_race_r_;
        for (int i = 0; i < z; ++i) {
          // cos(θ − θ_pit) from the cached trig: the exact angle is needed only near the pit.
          if (ball_c_[i] * defect_cos_[k] + ball_s_[i] * defect_sin_[k] < d.cos_reach) continue;
          const double x = race_r * WrapPi(ball_theta_[i] - defect_angle_[k]);
          if (outer) {
            extra_out_[i] += gap(d, x, true, approach_out0_[i]);
          } else {
            extra_in_[i] += gap(d, x, false, approach_in0_[i]);
          }
        }
        break;
      }
      case Location::kBall: {  // the defective ball is ball 0
        const double spin = defect_angle_[k];
        const double rb = 0.5 * m.ball_d_;
        // Facing the outer race at spin 0, the inner race half a turn later: 2 × BSF.
        extra_out_[0] += gap(d, rb * spin, true, approach_out0_[0]);
        const double back = spin < 0 ? spin + M_PI : spin - M_PI;  // in [−π, π)
        extra_in_[0] += gap(d, rb * back, false, approach_in0_[0]);
        break;
      }
      default:
        break;
    }
  }
}

}  // namespace bdx
