#include "engine/sim/load_distribution.h"

#include <algorithm>
#include <cmath>

#include "engine/sim/bisect.h"

namespace bdx {
namespace {

struct Residual {
  double fx, fy;         // Σ Q e − F e_load
  double jxx, jxy, jyy;  // ∂(Σ Q e)/∂u
};

Residual Evaluate(const StaticBearing& b, double load, double ux, double uy) {
  Residual r{-load, 0, 0, 0, 0};
  for (int j = 0; j < b.num_balls; ++j) {
    const double psi = b.ball0_angle_rad + 2 * M_PI * j / b.num_balls;
    const double c = std::cos(psi), s = std::sin(psi);
    const double delta = ux * c + uy * s - 0.5 * b.diametral_clearance_m;
    if (delta <= 0) continue;
    const double sq = std::sqrt(delta);
    const double q = b.stiffness_n_m15 * delta * sq;
    const double dq = 1.5 * b.stiffness_n_m15 * sq;
    r.fx += q * c;
    r.fy += q * s;
    r.jxx += dq * c * c;
    r.jxy += dq * c * s;
    r.jyy += dq * s * s;
  }
  return r;
}

}  // namespace

Status SolveStaticLoadDistribution(const StaticBearing& b, double load, StaticSolution* out) {
  if (b.num_balls < 3) return Status::InvalidArgument("num_balls must be >= 3");
  if (!(b.stiffness_n_m15 > 0)) return Status::InvalidArgument("stiffness_n_m15 must be > 0");
  // A negative clearance is an interference (a preloaded bearing): every ball is loaded.
  if (!std::isfinite(b.diametral_clearance_m))
    return Status::InvalidArgument("diametral_clearance_m must be finite");
  if (!(load > 0)) return Status::InvalidArgument("radial_load_n must be > 0");
  // Start from the continuous-theory displacement with a rough Q_max = 5 F/Z guess: it puts
  // at least one ball in contact, so the Jacobian is not singular along the load.
  double ux = 0.5 * b.diametral_clearance_m +
              std::pow(5.0 * load / (b.num_balls * b.stiffness_n_m15), 2.0 / 3.0);
  double uy = 0;
  Residual r = Evaluate(b, load, ux, uy);
  int it = 0;
  for (; it < 200; ++it) {
    const double norm = std::hypot(r.fx, r.fy);
    if (norm <= 1e-10 * load) break;
    // Regularise the transverse direction when only one ball (or a symmetric pair) carries
    // the load: a tiny stiffness keeps the 2×2 system solvable without changing the root.
    const double reg = 1e-12 * (r.jxx + r.jyy) + 1e-30;
    const double a = r.jxx + reg, bb = r.jxy, d = r.jyy + reg;
    const double det = a * d - bb * bb;
    const double dx = -(d * r.fx - bb * r.fy) / det;
    const double dy = -(-bb * r.fx + a * r.fy) / det;
    // Backtracking: the contact law is stiffening, a full Newton step can overshoot.
    double step = 1;
    Residual trial;
    for (int k = 0; k < 40; ++k) {
      trial = Evaluate(b, load, ux + step * dx, uy + step * dy);
      if (std::hypot(trial.fx, trial.fy) < norm) break;
      step *= 0.5;
    }
    ux += step * dx;
    uy += step * dy;
    r = trial;
  }
  if (std::hypot(r.fx, r.fy) > 1e-8 * load)
    return Status::Internal("static load distribution did not converge");
  out->shaft_along_load_m = ux;
  out->shaft_across_load_m = uy;
  out->iterations = it;
  out->ball_angle_rad.assign(b.num_balls, 0);
  out->ball_load_n.assign(b.num_balls, 0);
  for (int j = 0; j < b.num_balls; ++j) {
    const double psi = b.ball0_angle_rad + 2 * M_PI * j / b.num_balls;
    const double delta = ux * std::cos(psi) + uy * std::sin(psi) - 0.5 * b.diametral_clearance_m;
    out->ball_angle_rad[j] = std::remainder(psi, 2 * M_PI);
    out->ball_load_n[j] = delta > 0 ? b.stiffness_n_m15 * std::pow(delta, 1.5) : 0;
  }
  return Status::Ok();
}

double RadialLoadIntegral(double epsilon) {
  // Load zone: 1 − (1 − cos ψ)/(2ε) ≥ 0  ⇔  cos ψ ≥ 1 − 2ε.
  const double c = 1 - 2 * epsilon;
  const double psi_l = c <= -1 ? M_PI : std::acos(c);
  // Substituting ψ = ψ_l sin(t) … is not needed: the integrand vanishes like (ψ_l − ψ)^1.5 at
  // the zone edge, so composite Simpson converges fast enough with many panels.
  const int n = 4000;
  const double h = psi_l / n;
  auto f = [epsilon](double psi) {
    const double base = std::max(0.0, 1 - (1 - std::cos(psi)) / (2 * epsilon));
    return std::pow(base, 1.5) * std::cos(psi);
  };
  double sum = f(0) + f(psi_l);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(i * h);
  return 2 * (sum * h / 3) / (2 * M_PI);  // symmetric about ψ = 0
}

Status SolveContinuousLoadZone(int num_balls, double k, double pd, double load,
                               ContinuousLoadZone* out) {
  if (num_balls < 3) return Status::InvalidArgument("num_balls must be >= 3");
  if (!(k > 0)) return Status::InvalidArgument("stiffness_n_m15 must be > 0");
  if (!(pd >= 0)) return Status::InvalidArgument("diametral_clearance_m must be >= 0");
  if (!(load > 0)) return Status::InvalidArgument("radial_load_n must be > 0");
  auto force = [&](double dr) {
    const double eps = 0.5 * (1 - pd / (2 * dr));
    return num_balls * k * std::pow(dr - pd / 2, 1.5) * RadialLoadIntegral(eps);
  };
  double lo = pd / 2 * (1 + 1e-12) + 1e-15, hi = pd / 2 + 1e-6;
  while (force(hi) < load) hi = pd / 2 + 2 * (hi - pd / 2);
  const double dr = BisectIncreasing(force, load, lo, hi, 0, 1e-15);
  out->shaft_along_load_m = dr;
  out->epsilon = 0.5 * (1 - pd / (2 * dr));
  out->half_angle_rad = std::acos(std::min(1.0, pd / (2 * dr)));
  out->max_ball_load_n = k * std::pow(dr - pd / 2, 1.5);
  return Status::Ok();
}

}  // namespace bdx
