// The shaft speed of a window recorded without a tachometer, searched around a nominal speed
// (the asset's or the user's): the candidate whose shaft-harmonic family (in the spectrum)
// and fault-line families (BPFO, BPFI, 2×BSF: in the spectrum of the squared signal, i.e. the
// squared envelope) stand highest over their neighbourhood. Harmonic-sum search as in
// Randall & Antoni, "Rolling element bearing diagnostics — a tutorial" (MSSP 2011, §2.1 on
// speed variation); every family scales with the shaft rate, so one candidate grid serves all.
#ifndef BEARINGDX_ENGINE_DSP_SPEED_ESTIMATE_H_
#define BEARINGDX_ENGINE_DSP_SPEED_ESTIMATE_H_

#include <cstddef>
#include <string>

#include "engine/core/bearing.h"
#include "engine/core/status.h"

namespace bdx {

struct SpeedEstimateOptions {
  double search_fraction = 0.10;  // candidates nominal × [1 − f, 1 + f]; in (0, 0.5]
  double step_fraction = 5e-4;    // candidate spacing relative to nominal; in (0, 0.01]
  int shaft_harmonics = 8;        // shaft harmonics 1..N scored in the spectrum; 1..64
  int fault_harmonics = 3;        // fault-line harmonics 1..M scored in the envelope; 0..16
  int zero_pad = 4;               // FFT length = zero_pad × next power of two ≥ n; 1..16
  bool IsValid(std::string* error) const;
};

struct SpeedEstimate {
  double shaft_speed_rpm = 0;  // the best candidate, rpm
  // (1 − best score elsewhere, beyond 1 % of nominal, / best score) × min(1, best score / 4):
  // 0 when another speed explains the spectrum as well or no line stands out, 1 when strong
  // lines fit this speed only. Below ≈ 0.2 the estimate is a guess.
  double confidence = 0;
};

// `samples`: n values at fs_hz (g); nominal_rpm > 0. InvalidArgument for bad arguments or
// options (naming the field), or for a window too short to resolve the search step.
Status EstimateShaftSpeed(const float* samples, size_t n, double fs_hz, double nominal_rpm,
                          const BearingGeometry& bearing, const SpeedEstimateOptions& options,
                          SpeedEstimate* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_SPEED_ESTIMATE_H_
