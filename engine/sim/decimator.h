// Anti-alias FIR decimation from the integrator's rate to the requested output rate.
// A Kaiser-windowed sinc design (the window from engine/dsp/kaiser.h).
#ifndef BEARINGDX_ENGINE_SIM_DECIMATOR_H_
#define BEARINGDX_ENGINE_SIM_DECIMATOR_H_

#include <vector>

#include "engine/core/status.h"

namespace bdx {

struct DecimatorDesign {
  int factor = 1;              // input rate / output rate, ≥ 1
  double pass_fraction = 0.4;  // pass band edge / output rate
  double stop_fraction = 0.5;  // stop band edge / output rate (≤ 0.5: no aliasing at all)
  double attenuation_db = 80;  // stop band attenuation
  bool IsValid(std::string* error) const;
};

// Linear-phase low-pass taps (odd length, unit DC gain) for decimation by design.factor.
// Group delay (taps − 1)/2 input samples.
Status DesignDecimationFilter(const DecimatorDesign& design, std::vector<double>* taps);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_DECIMATOR_H_
