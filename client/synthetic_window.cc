#include "client/synthetic_window.h"

#include <cmath>
#include <numbers>
#include <random>

#include "engine/core/bearing.h"

namespace bdx {

std::vector<float> MakeSyntheticWindow(const SyntheticWindowOptions& o) {
  const size_t n = static_cast<size_t>(std::llround(o.duration_s * o.sample_rate_hz));
  std::vector<float> x(n);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, o.noise_g_rms);
  BearingGeometry g;
  if (!FindBearing("6205-2RS", &g).ok()) return {};  // built in: cannot fail
  const double period_s = 1.0 / ComputeFaultFrequencies(g, o.shaft_speed_rpm).bpfo_hz;
  for (size_t i = 0; i < n; ++i) {
    const double t = i / o.sample_rate_hz;
    const double since = std::fmod(t, period_s);  // time since the last impact
    const double burst = o.burst_g * std::exp(-since / o.decay_s) *
                         std::sin(2 * std::numbers::pi * o.resonance_hz * since);
    x[i] = static_cast<float>(burst + noise(rng));
  }
  return x;
}

}  // namespace bdx
