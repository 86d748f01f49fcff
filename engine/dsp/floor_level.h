// The level a vibration keeps between its impacts: a low quantile of its RMS over short blocks.
// A defect's impacts are short bursts that leave most blocks alone, so the quantile reads the
// floor under them (the background, and any ringing that fills the gaps between impacts),
// where the RMS of the whole window mixes both. `diagctl fidelity` compares the recordings'
// floor with the database rows' (README, "The impact's height").
#ifndef BEARINGDX_ENGINE_DSP_FLOOR_LEVEL_H_
#define BEARINGDX_ENGINE_DSP_FLOOR_LEVEL_H_

#include <cstddef>
#include <string>

#include "engine/core/status.h"

namespace bdx {

struct FloorLevelOptions {
  // Block length, s: 1 ms is 12 samples at 12 kHz, shorter than a CWRU impact's spacing
  // (6.2 ms at BPFI, 1797 rpm) and about its decay (0.5-0.8 ms to 1/e).
  double block_s = 1e-3;
  // Quantile of the blocks' RMS, in (0, 1): 0.2 lies under an impact train's bursts but above
  // the few blocks a Gaussian background leaves nearly empty.
  double quantile = 0.2;
  bool IsValid(std::string* error) const;
};

// The `quantile` of the RMS over consecutive blocks of round(block_s · fs_hz) samples of
// x[0..n) (its mean removed), in x's unit (g). For white Gaussian noise of σ and 12-sample
// blocks it is σ·√(χ²₁₂(0.2) / 12) = 0.807 σ. InvalidArgument for invalid options, fs_hz ≤ 0,
// a block under 2 samples or fewer than 10 blocks.
Status FloorLevel(const double* x, size_t n, double fs_hz, const FloorLevelOptions& options,
                  double* floor);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_FLOOR_LEVEL_H_
