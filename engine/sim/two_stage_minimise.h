// A bounded minimisation in two stages, as both calibrations run it: a global search (NLopt
// DIRECT-L, a fixed budget) over the box, then a local one (BOBYQA) from the best point found,
// to a tolerance. Derivative-free: each evaluation is a simulation.
#ifndef BEARINGDX_ENGINE_SIM_TWO_STAGE_MINIMISE_H_
#define BEARINGDX_ENGINE_SIM_TWO_STAGE_MINIMISE_H_

#include <functional>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

struct TwoStageOptions {
  int global_evaluations = 0;     // DIRECT-L budget; 0 skips the global stage
  int local_max_evaluations = 0;  // BOBYQA cap; 0 skips the local stage
  double local_xtol_abs = 1e-5;   // BOBYQA stops when a step moves every parameter less
  double local_ftol_rel = 0;      // ... or the objective by less (relative); 0: off
  double local_initial_step = 0.1;
};

struct TwoStageResult {
  std::vector<double> x;  // the best point seen by either stage, or the start
  double f = 0;           // its objective
  bool moved = false;     // x is not the start
  int global_evaluations = 0;
  int local_evaluations = 0;
  bool local_converged = false;  // the local stage stopped on a tolerance, not its cap
};

// Minimises `cost` over [lower, upper] from `x0`, whose objective `f0` the caller has already
// evaluated. `evaluations` (the caller's counter, incremented by `cost`) lets each stage's use
// be reported. Internal for an NLopt failure; a cost that fails should return a huge value and
// keep its own error.
Status TwoStageMinimise(const std::function<double(const double*)>& cost,
                        const std::vector<double>& lower, const std::vector<double>& upper,
                        const std::vector<double>& x0, double f0, const int* evaluations,
                        const TwoStageOptions& options, TwoStageResult* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_TWO_STAGE_MINIMISE_H_
