// A deterministic synthetic vibration window: white noise plus decaying resonance bursts at a
// bearing's outer-race pass frequency. Used by `diagctl bench` when no --file is given, and
// by the integration tests.
#ifndef BEARINGDX_CLIENT_SYNTHETIC_WINDOW_H_
#define BEARINGDX_CLIENT_SYNTHETIC_WINDOW_H_

#include <cstdint>
#include <vector>

namespace bdx {

struct SyntheticWindowOptions {
  double duration_s = 1.0;        // window length, s
  double sample_rate_hz = 12000;  // Hz
  double shaft_speed_rpm = 1797;  // sets the burst rate (BPFO of 6205-2RS)
  double noise_g_rms = 0.05;      // white noise, g RMS
  double burst_g = 0.5;           // peak of each burst, g; 0 = noise only
  double resonance_hz = 3000;     // ringing frequency of a burst, Hz
  double decay_s = 0.0008;        // e-folding time of a burst, s
  uint64_t seed = 1;              // same options → same samples
};

// Acceleration in g.
std::vector<float> MakeSyntheticWindow(const SyntheticWindowOptions& options);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_SYNTHETIC_WINDOW_H_
